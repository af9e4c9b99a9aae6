// Campaign files (campaign_file.hpp; docs/campaigns.md).
#include "granjam/campaign/campaign_file.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "granjam/util/errors.hpp"

namespace granjam::campaign {
namespace {

namespace fs = std::filesystem;

std::string where(const std::string& file, const toml::node& n) {
  return fmt::format("{}:{}", file, n.source().begin.line);
}

/// A TOML scalar as pack's command line writes it. Numbers keep their shortest round-trip form.
std::string value_text(const std::string& file, const std::string& key, const toml::node& n, bool is_flag) {
  if (is_flag) {
    if (!n.is_boolean()) throw InputError(where(file, n), fmt::format("key '{}': must be true or false", key));
    return *n.value<bool>() ? "true" : "false";
  }
  if (n.is_integer()) return fmt::format("{}", *n.value<std::int64_t>());
  if (n.is_floating_point()) {
    const double v = *n.value<double>();
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    return fmt::format("{}", v);
  }
  if (n.is_string()) return *n.value<std::string>();
  throw InputError(where(file, n), fmt::format("key '{}': must be a number or a string", key));
}

/// The value a grid entry stands for, to find one listed twice: numbers by their value (0.1 and
/// "0.10", inf and "Infinity" are one value and would make two units of the same packing), any
/// other text as written.
std::string value_identity(const std::string& text) {
  if (text.empty()) return text;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || std::isspace(static_cast<unsigned char>(text.front()))) return text;
  return std::isinf(v) ? (v > 0 ? "inf" : "-inf") : fmt::format("{}", v);
}

/// File-name-safe form of a value for unit names.
std::string name_part(const std::string& v) {
  std::string s;
  for (char c : v) s += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+') ? c : '_';
  return s;
}

void append_setting(std::vector<std::string>& args, const Setting& s, bool is_flag) {
  std::string option = "--" + s.key;  // keep_ladder -> --keep-ladder, flags and options alike
  for (char& c : option)
    if (c == '_') c = '-';
  if (is_flag) {
    if (s.value == "true") args.push_back(option);
    return;
  }
  args.push_back(option);
  args.push_back(s.value);
}

}  // namespace

Campaign read_campaign(const std::string& path, const KeyCheck& check) {
  Campaign c;
  c.file = path;
  if (fs::is_directory(path))
    throw InputError(path, fmt::format("'{}' is a directory; give the campaign's TOML file (or --status DIR)", path));
  if (!fs::is_regular_file(path)) throw InputError(path, fmt::format("campaign file '{}' does not exist", path));
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}", path, e.source().begin.line), fmt::format("{}", e.description()));
  }
  for (const auto& [k, v] : root)
    if (k != "campaign" && k != "grid" && k != "pack")
      throw InputError(where(path, v), fmt::format("unknown table or key '{}' (campaign, grid and pack exist)", k.str()));

  const fs::path base = fs::absolute(path).parent_path();
  const toml::table* head = root["campaign"].as_table();
  if (!head) throw InputError(path, "missing table [campaign] with output = \"DIR\"");
  for (const auto& [k, v] : *head) {
    if (k == "output") {
      if (!v.is_string() || v.value<std::string>()->empty())
        throw InputError(where(path, v), "key 'output': must be a directory name");
      c.output = (base / *v.value<std::string>()).lexically_normal().string();
    } else if (k == "checkpoint_every") {
      const auto s = v.value<double>();
      if (!s || !(*s > 0.0) || !std::isfinite(*s))
        throw InputError(where(path, v), "key 'checkpoint_every': must be a number of seconds > 0");
      c.checkpoint_every = *s;
    } else {
      throw InputError(where(path, v),
                       fmt::format("unknown key '{}' in [campaign] (output and checkpoint_every exist)", k.str()));
    }
  }
  if (c.output.empty()) throw InputError(where(path, *head), "[campaign] needs output = \"DIR\"");

  // Keys the sweep itself sets for every unit.
  // ("check" would make pack only check its options: a unit that never writes its packing.)
  const std::set<std::string> reserved = {"output", "o",     "checkpoint", "checkpoint_every", "resume",
                                          "json",   "quiet", "help",       "check"};
  auto checked = [&](const std::string& key, const toml::node& n, bool& is_flag) {
    if (reserved.count(key))
      throw InputError(where(path, n), fmt::format("key '{}': set by granjam sweep itself, not by the campaign", key));
    if (!check(key, is_flag))
      throw InputError(where(path, n), fmt::format("unknown key '{}' (not an option of granjam pack)", key));
  };
  std::set<std::string> flags;
  if (const toml::table* grid = root["grid"].as_table()) {
    for (const auto& [k, v] : *grid) {
      const std::string key(k.str());
      bool is_flag = false;
      checked(key, v, is_flag);
      if (is_flag) flags.insert(key);
      const toml::array* values = v.as_array();
      if (!values || values->empty())
        throw InputError(where(path, v), fmt::format("key '{}': a [grid] entry must be a non-empty list", key));
      std::vector<Setting> list;
      std::map<std::string, std::string> seen;  // value_identity -> the text first listed
      for (const toml::node& x : *values) {
        const std::string text = value_text(path, key, x, is_flag);
        const auto [it, fresh] = seen.emplace(value_identity(text), text);
        if (!fresh)
          throw InputError(where(path, x), it->second == text
                                               ? fmt::format("key '{}': value {} is listed twice", key, text)
                                               : fmt::format("key '{}': value {} is {} again", key, text, it->second));
        list.push_back({key, text, static_cast<int>(x.source().begin.line)});
      }
      c.grid.emplace_back(key, list);
    }
  }
  if (c.grid.empty()) throw InputError(path, "missing table [grid] (at least one key with a list of values)");
  if (const toml::table* pack = root["pack"].as_table()) {
    for (const auto& [k, v] : *pack) {
      const std::string key(k.str());
      bool is_flag = false;
      checked(key, v, is_flag);
      if (is_flag) flags.insert(key);
      for (const auto& g : c.grid)
        if (g.first == key) throw InputError(where(path, v), fmt::format("key '{}': in both [grid] and [pack]", key));
      c.shared.push_back({key, value_text(path, key, v, is_flag), static_cast<int>(v.source().begin.line)});
    }
  }

  // The product of the grid, the first key varying slowest.
  std::vector<std::size_t> index(c.grid.size(), 0);
  while (true) {
    Unit u;
    for (std::size_t g = 0; g < c.grid.size(); ++g) {
      const Setting& s = c.grid[g].second[index[g]];
      u.parameters.push_back(s);
      u.name += (u.name.empty() ? "" : "_") + name_part(s.key) + name_part(s.value);
      append_setting(u.pack_args, s, flags.count(s.key) > 0);
    }
    for (const Setting& s : c.shared) append_setting(u.pack_args, s, flags.count(s.key) > 0);
    c.units.push_back(std::move(u));
    std::size_t g = c.grid.size();
    while (g > 0 && ++index[g - 1] == c.grid[g - 1].second.size()) index[--g] = 0;
    if (g == 0) break;
  }
  std::set<std::string> names;
  for (const Unit& u : c.units)
    if (!names.insert(u.name).second)
      throw InputError(path, fmt::format("two units would share the name '{}': make the grid values distinct", u.name));

  c.fingerprint = fmt::format("checkpoint_every={}\n", c.checkpoint_every);
  for (const auto& [key, list] : c.grid) {
    c.fingerprint += "grid." + key + "=";
    for (const Setting& s : list) c.fingerprint += s.value + ",";
    c.fingerprint += "\n";
  }
  for (const Setting& s : c.shared) c.fingerprint += "pack." + s.key + "=" + s.value + "\n";
  return c;
}

}  // namespace granjam::campaign
