#!/usr/bin/env python3
"""The man page and the bash completion of aerobif, generated from the built binary's --help.

    aerobif_help.py man  BUILD/tools/aerobif OUT/aerobif.1
    aerobif_help.py bash BUILD/tools/aerobif OUT/aerobif.bash-completion
    aerobif_help.py json BUILD/tools/aerobif -          # the parsed help, for a look

Run by the build (tools/CMakeLists.txt, target aerobif_help_files); standard-library Python 3
only. It reads CLI11's help layout: a description line, "Usage: PROG ...", then sections
"Positionals:", "Options:", "Subcommands:" of two-space-indented rows "NAMES [TYPE] [...]  text"
(TYPE is TEXT, INT, FLOAT, with "=default" or ":{a,b}" for a fixed set of values). The page's date
is SOURCE_DATE_EPOCH when set (reproducible builds), else today.
"""
import datetime
import json
import os
import re
import subprocess
import sys

ROW = re.compile(r"^  (\S(?:.*?\S)?)(?: {2,}(\S.*))?$")
# TYPE, TYPE=default, TYPE:{a,b} (a fixed set), TYPE:CHECK (a validator, e.g. INT:POSITIVE).
TYPE = re.compile(r"^(TEXT|INT|FLOAT|UINT|NUMBER|BOOLEAN|PATH|FILE|DIR)(?:=(\S+)|:\{([^}]*)\}|:[A-Z]\S*)?$")


def help_text(binary, *args):
    out = subprocess.run([binary, *args, "--help"], capture_output=True, text=True, check=True)
    return out.stdout


def parse_row(names_part):
    """'--units TEXT:{si,imperial}' -> names, value type, default, choices, repeatable, required."""
    tokens = names_part.split()
    row = {"names": tokens[0].split(","), "type": None, "default": None, "choices": [],
           "repeatable": False, "required": False}
    for tok in tokens[1:]:
        m = TYPE.match(tok)
        if m:
            row["type"], row["default"] = m.group(1), m.group(2)
            row["choices"] = [c for c in (m.group(3) or "").split(",") if c]
        elif tok == "...":
            row["repeatable"] = True
        elif tok == "REQUIRED":
            row["required"] = True
    return row


def parse_help(text, prog):
    """One command's help: description, usage, positionals, options, subcommands."""
    lines = text.splitlines()
    doc = {"description": "", "usage": "", "positionals": [], "options": [], "subcommands": []}
    section = None
    pending = None  # a row whose description CLI11 put on the next line (long names)
    for line in lines:
        if line.startswith("Usage: "):
            usage = line[len("Usage: "):]
            first, _, rest = usage.partition(" ")
            doc["usage"] = (prog + " " + rest).strip() if first.endswith(prog) else usage
            continue
        if section is None and not doc["usage"] and line.strip():
            doc["description"] += (" " if doc["description"] else "") + line.strip()
            continue
        if line in ("Positionals:", "Options:", "Subcommands:"):
            section = {"Positionals:": "positionals", "Options:": "options",
                       "Subcommands:": "subcommands"}[line]
            continue
        if not line.strip() or section is None:
            continue
        if pending is not None and line.startswith("    "):
            pending["help"] = line.strip()
            pending = None
            continue
        m = ROW.match(line)
        if not m:
            continue
        if section == "subcommands":
            doc["subcommands"].append({"name": m.group(1), "help": m.group(2) or ""})
            continue
        row = parse_row(m.group(1))
        row["help"] = m.group(2) or ""
        if not m.group(2):
            pending = row
        doc[section].append(row)
    return doc


def read_cli(binary):
    prog = "aerobif"
    top = parse_help(help_text(binary), prog)
    version = subprocess.run([binary, "--version"], capture_output=True, text=True, check=True).stdout
    top["version"] = version.splitlines()[0].split()[-1] if version.strip() else "unknown"
    top["commands"] = []
    for sub in top["subcommands"]:
        doc = parse_help(help_text(binary, sub["name"]), prog)
        doc["name"] = sub["name"]
        top["commands"].append(doc)
    return top


# ---------------------------------------------------------------- man page (roff, man(7))
def roff(text):
    text = text.replace("\\", "\\e").replace("-", "\\-")
    return ("\\&" + text) if text[:1] in (".", "'") else text


def option_label(row):
    names = ", ".join("\\fB" + roff(n) + "\\fR" for n in row["names"])
    if row["type"]:
        value = "{" + ",".join(row["choices"]) + "}" if row["choices"] else row["type"]
        names += " \\fI" + roff(value) + "\\fR"
    if row["repeatable"]:
        names += " ..."
    return names


def option_help(row):
    text = roff(row["help"])
    if row["default"] is not None:
        text += " (default: " + roff(row["default"]) + ")"
    return text


def man_page(cli):
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    day = (datetime.datetime.fromtimestamp(int(epoch), datetime.timezone.utc).date() if epoch
           else datetime.date.today())
    out = [
        '.\\" Generated from "aerobif --help" by tools/install/aerobif_help.py: do not edit.',
        f'.TH AEROBIF 1 "{day.isoformat()}" "aerobif {cli["version"]}" "User Commands"',
        ".SH NAME",
        "aerobif \\- " + roff(cli["description"].removeprefix("aerobif: ")),
        ".SH SYNOPSIS",
    ]
    for cmd in cli["commands"]:
        out += [".br", "\\fBaerobif\\fR " + roff(cmd["usage"].removeprefix("aerobif "))]
    out += [".br", "\\fBaerobif\\fR \\fB\\-\\-help\\fR | \\fB\\-\\-version\\fR", ".SH OPTIONS"]
    for row in cli["options"]:
        out += [".TP", option_label(row), option_help(row)]
    out.append(".SH COMMANDS")
    for cmd in cli["commands"]:
        out += [".SS " + roff(cmd["name"]), "\\fBaerobif\\fR " + roff(cmd["usage"].removeprefix("aerobif ")),
                ".PP", roff(cmd["description"])]
        for row in cmd["positionals"]:
            out += [".TP", "\\fI" + roff(row["names"][0]) + "\\fR", option_help(row)]
        for row in cmd["options"]:
            if row["names"] == ["-h", "--help"]:
                continue
            out += [".TP", option_label(row), option_help(row)]
    out += [
        ".SH EXIT STATUS",
        ".TP", "0", "complete: every branch (curve, run, optimisation) ended as it should",
        ".TP", "1", "failed: a result file could not be written, or an internal error",
        ".TP", "2", roff("bad input: one line on stderr, FILE: KEY: reason; nothing is written"),
        ".TP", "3", roff("partial result: a branch stopped early, an integration failed mid-way, or the run "
                         "was interrupted (SIGINT, SIGTERM, SIGHUP); what was computed is written"),
        ".SH ENVIRONMENT",
        ".TP", "\\fBAEROBIF_PLOT_DIR\\fR",
        roff("directory of the plot scripts; default PREFIX/share/aerobif/plot next to the executable "
             "(PREFIX/bin/aerobif), else the source tree's tools/plot"),
        ".TP", "\\fBAEROBIF_PYTHON\\fR", roff("the Python interpreter of the plots (default /usr/bin/python3)"),
        ".TP", "\\fBPYTHONPATH\\fR",
        roff("kept for the plot scripts, after the directory of the aerobif Python package "
             "(PREFIX/share/aerobif/python)"),
        ".SH FILES",
        ".TP", roff("PREFIX/share/aerobif/cases/*.toml"), "the shipped example cases, commented",
        ".TP", roff("PREFIX/share/aerobif/plot, PREFIX/share/aerobif/python"),
        "the plot scripts and the Python package they import",
        ".TP", roff("PREFIX/share/doc/aerobif"), "the reference documentation",
        ".SH EXAMPLE",
        ".nf",
        roff("aerobif diagram PREFIX/share/aerobif/cases/brusselator.toml --out runs/bru"),
        roff("aerobif list runs/bru"),
        roff("aerobif plot runs/bru --units si"),
        ".fi",
    ]
    return "\n".join(out) + "\n"


# ---------------------------------------------------------------- bash completion
def words(items):
    return " ".join(items)


def bash_completion(cli):
    commands = [c["name"] for c in cli["commands"]]
    top_opts = [n for row in cli["options"] for n in row["names"]]
    cases = []
    for cmd in cli["commands"]:
        opts = [n for row in cmd["options"] for n in row["names"]]
        valued = [n for row in cmd["options"] if row["type"] for n in row["names"]]
        choice_cases = []
        for row in cmd["options"]:
            if row["choices"]:
                choice_cases.append(f'      {"|".join(row["names"])}) COMPREPLY=($(compgen -W "{words(row["choices"])}" -- "$cur")); return ;;')
        # Positional arguments: a case file (*.toml) or a run directory (RUN_DIR, RUN_DIR/LABEL).
        positional = "_aerobif_files toml" if any(r["names"][0] == "case" for r in cmd["positionals"]) else "_aerobif_dirs"
        cases.append("\n".join([
            f"    {cmd['name']})",
            f'      case "$prev" in',
            *choice_cases,
            f'      --out|--from) _aerobif_dirs; return ;;',
            f'      {"|".join(valued) or "--never"}) return ;;',
            f"      esac",
            f'      if [[ $cur == -* ]]; then COMPREPLY=($(compgen -W "{words(opts)}" -- "$cur")); else {positional}; fi',
            f"      ;;",
        ]))
    return f"""# bash completion for aerobif {cli['version']}.
# Generated from "aerobif --help" by tools/install/aerobif_help.py: do not edit.
# Installed as PREFIX/share/bash-completion/completions/aerobif (loaded on first use by the
# bash-completion package); or: source this file.
_aerobif_files() {{
  local IFS=$'\\n'
  COMPREPLY=($(compgen -o plusdirs -f -X "!*.$1" -- "$cur"))
  compopt -o filenames 2>/dev/null
}}
_aerobif_dirs() {{
  local IFS=$'\\n'
  COMPREPLY=($(compgen -d -- "$cur"))
  compopt -o filenames 2>/dev/null
}}
_aerobif() {{
  local cur=${{COMP_WORDS[COMP_CWORD]}} prev=${{COMP_WORDS[COMP_CWORD-1]}} sub="" i
  for ((i = 1; i < COMP_CWORD; i++)); do
    case "${{COMP_WORDS[i]}}" in
      {"|".join(commands)}) sub=${{COMP_WORDS[i]}}; break ;;
    esac
  done
  case "$sub" in
    "") COMPREPLY=($(compgen -W "{words(commands + top_opts)}" -- "$cur")) ;;
{chr(10).join(cases)}
  esac
}}
complete -F _aerobif aerobif
"""


def main():
    if len(sys.argv) != 4 or sys.argv[1] not in ("man", "bash", "json"):
        sys.exit(__doc__)
    kind, binary, out = sys.argv[1:]
    cli = read_cli(binary)
    text = {"man": man_page, "bash": bash_completion,
            "json": lambda c: json.dumps(c, indent=1) + "\n"}[kind](cli)
    if out == "-":
        sys.stdout.write(text)
    else:
        with open(out, "w", encoding="utf-8") as f:
            f.write(text)


if __name__ == "__main__":
    main()
