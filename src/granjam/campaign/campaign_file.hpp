// A campaign file (TOML; docs/campaigns.md, examples/campaign.toml): a grid of granjam pack
// settings, each combination one unit of work named by its parameters.
//
//   [campaign]  output = "DIR" (relative to the file), checkpoint_every = seconds
//   [grid]      KEY = [v1, v2, ...]   every combination of these is one unit
//   [pack]      KEY = value           shared by every unit
//
// KEY is any option of granjam pack without the leading dashes, '-' written as '_' (mu, phi_init,
// pressure, jamming, seed, n, inertial_number, ...). Which keys exist is the caller's business
// (the CLI asks the pack command), so that this parser and pack never disagree.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace granjam::campaign {

/// One setting: its key, its value as pack's command line takes it ("0.3", "inf", "true"), and
/// where the file gives it (for error messages).
struct Setting {
  std::string key;
  std::string value;
  int line = 0;
};

/// One unit of work: the varying settings that name it and the full pack arguments.
struct Unit {
  std::string name;                   ///< e.g. "mu0.3_phi_init0.55_seed1" (file-name safe)
  std::vector<Setting> parameters;    ///< the grid values of this unit
  std::vector<std::string> pack_args; ///< "--key value" pairs (flags alone), grid and shared
};

struct Campaign {
  std::string file;               ///< the campaign file as given
  std::string output;             ///< output directory (resolved against the file's directory)
  double checkpoint_every = 300;  ///< seconds of wall time between a unit's checkpoints
  std::vector<std::pair<std::string, std::vector<Setting>>> grid;  ///< in the file's order
  std::vector<Setting> shared;
  std::vector<Unit> units;        ///< the grid's product, the first key varying slowest
  std::string fingerprint;        ///< canonical text of every setting: equal campaigns, equal text
};

/// Is `key` a pack option that a campaign may set, and is it a flag (no value)? Returns false
/// for unknown keys; sets `is_flag`.
using KeyCheck = std::function<bool(const std::string& key, bool& is_flag)>;

/// Reads and checks a campaign file. Errors (missing file, TOML syntax, unknown table or key, a
/// key both in [grid] and [pack], an empty grid list, a value of the wrong type) throw
/// InputError("FILE:LINE", "key 'K': what") naming the file, line and key.
Campaign read_campaign(const std::string& path, const KeyCheck& check);

}  // namespace granjam::campaign
