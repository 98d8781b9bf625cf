// Checks on input before it is used: files before they are opened (regular files of bounded
// size only), integers before they are narrowed, strings before they are written back as TOML.
// Each failure is an InputError (exit 2, one line "FILE: KEY: reason").
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>

namespace aerobif {

/// Largest case file, section file or other hand-written input the commands read: 16 MiB (a
/// case file is a few kB; a Selig coordinate file a few tens of kB).
inline constexpr std::uintmax_t kMaxInputFileBytes = std::uintmax_t{16} << 20;
/// Largest run-directory document read back (diagram.json, sweep.json, manifest.toml): 256 MiB
/// (the HGW runs of models/cases write a few MB).
inline constexpr std::uintmax_t kMaxRunFileBytes = std::uintmax_t{256} << 20;

/// Throws InputError(file, key, reason) unless `path` exists and is a regular file (symbolic links
/// followed) of at most `max_bytes`: a FIFO would block its reader forever and a device such as
/// /dev/zero never ends. `file` and `key` place the error: the file itself with key "-", or the
/// case file and the key that named `path`. Call it before every open of an input file.
void check_input_file(const std::filesystem::path& path, const std::string& file, const std::string& key,
                      std::uintmax_t max_bytes = kMaxInputFileBytes);

/// The name of a case file: its stem, which names the default run directory runs/<stem>. Throws
/// InputError(path, "-", ...) for a stem of dots only ("...toml" → "..", "..toml" → ".") or none
/// (".toml"): runs/.. would be the working directory itself.
std::string case_name(const std::filesystem::path& path);

/// `value` as a long when lo ≤ value ≤ hi, else InputError(file, key, "must lie in [lo, hi] (got
/// value)"): TOML integers are 64-bit, the settings int, and a narrowing cast wraps silently
/// (4294967297 → 1).
long checked_integer(long long value, long lo, long hi, const std::string& file, const std::string& key);
/// The same for an integral floating-point value (1e300 is not narrowed either).
long checked_integer(double value, long lo, long hi, const std::string& file, const std::string& key);

/// `s` as a TOML basic string, quotes included, with ", \ and control characters escaped: the
/// form in which [model.options] strings travel (and are written to manifest.toml).
std::string toml_quoted(const std::string& s);

}  // namespace aerobif
