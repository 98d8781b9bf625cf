// `--set KEY=VALUE` on a parsed case file: shared by the model case files and the [cfd] table.
#pragma once
#include <string>
#include <vector>

#include <toml++/toml.h>

namespace aerobif {

/// Sets root[path] = value, creating tables along the path. `value` is read as TOML (a number, a
/// string in quotes, an array …) or, when it does not parse, taken as a bare string. `name` (the
/// key as the user wrote it) goes into the error if a step of the path is not a table.
void assign_dotted_key(toml::table& root, const std::vector<std::string>& path, const std::string& name,
                       const std::string& value);

}  // namespace aerobif
