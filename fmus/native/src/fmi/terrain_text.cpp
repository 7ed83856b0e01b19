#include "ismpc/fmi/terrain_text.hpp"

#include <algorithm>
#include <map>

#include "ismpc/fmi/json.hpp"

namespace ismpc::fmi {

namespace {

bool blank(const std::string& text) { return text.find_first_not_of(" \t\r\n") == std::string::npos; }

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// The entry's members, exactly the keys given.
const std::map<std::string, json::Value>& entry(const json::Value& item, const std::string& where,
                                                const std::vector<std::string>& keys) {
  if (!item.is_object()) throw ConfigError(where + ": expected a mapping with keys " + join(keys));
  const auto& members = item.object(where);
  std::vector<std::string> unknown, missing;
  for (const auto& [k, _] : members)
    if (std::find(keys.begin(), keys.end(), k) == keys.end()) unknown.push_back(k);
  for (const auto& k : keys)
    if (!members.count(k)) missing.push_back(k);
  if (!unknown.empty() || !missing.empty())
    throw ConfigError(where + ": unknown keys [" + join(unknown) + "], missing keys [" + join(missing) +
                      "]; expected " + join(keys));
  return members;
}

Interval interval(const json::Value& v, const std::string& where) {
  const auto& items = v.array(where);
  if (items.size() != 2) throw ConfigError(where + ": expected [min, max]");
  const Interval out{items[0].number(where + "[0]"), items[1].number(where + "[1]")};
  if (!(out[0] < out[1])) throw ConfigError(where + ": [min, max] must be an increasing interval");
  return out;
}

}  // namespace

Terrain terrain_from_json(const std::string& text) {
  Terrain terrain;
  if (blank(text)) return terrain;
  const json::Value data = json::Value::parse(text);
  if (data.is_null()) return terrain;
  if (!data.is_object()) throw ConfigError("terrain: expected a mapping with keys patches, ramps, overhangs");
  for (const auto& [key, _] : data.object("terrain"))
    if (key != "patches" && key != "ramps" && key != "overhangs")
      throw ConfigError("terrain: unknown key " + key + "; valid: patches, ramps, overhangs");
  auto items = [&](const char* kind) -> std::vector<json::Value> {
    const json::Value* v = data.find(kind);
    if (v == nullptr || v->is_null()) return {};
    return v->array(std::string("terrain.") + kind);
  };
  const auto patches = items("patches");
  for (std::size_t i = 0; i < patches.size(); ++i) {
    const std::string where = "terrain.patches[" + std::to_string(i) + "]";
    const auto& m = entry(patches[i], where, {"x_m", "y_m", "z_m"});
    terrain.patches.push_back({interval(m.at("x_m"), where + ".x_m"), interval(m.at("y_m"), where + ".y_m"),
                               m.at("z_m").number(where + ".z_m")});
  }
  const auto ramps = items("ramps");
  for (std::size_t i = 0; i < ramps.size(); ++i) {
    const std::string where = "terrain.ramps[" + std::to_string(i) + "]";
    const auto& m = entry(ramps[i], where, {"x_m", "y_m", "z_m", "slope_deg"});
    terrain.ramps.push_back({interval(m.at("x_m"), where + ".x_m"), interval(m.at("y_m"), where + ".y_m"),
                             m.at("z_m").number(where + ".z_m"), m.at("slope_deg").number(where + ".slope_deg")});
  }
  const auto overhangs = items("overhangs");
  for (std::size_t i = 0; i < overhangs.size(); ++i) {
    const std::string where = "terrain.overhangs[" + std::to_string(i) + "]";
    const auto& m = entry(overhangs[i], where, {"x_m", "y_m", "z_m"});
    terrain.overhangs.push_back({interval(m.at("x_m"), where + ".x_m"), interval(m.at("y_m"), where + ".y_m"),
                                 interval(m.at("z_m"), where + ".z_m")});
  }
  return terrain;
}

std::vector<planner::FootstepSpec> footsteps_from_json(const std::string& text) {
  std::vector<planner::FootstepSpec> specs;
  if (blank(text)) return specs;
  const json::Value data = json::Value::parse(text);
  if (data.is_null()) return specs;
  const char* shape =
      "footsteps: expected a list of mappings such as {\"x_m\": 0.15, \"y_m\": -0.09, "
      "\"single_support_s\": 0.5, \"transition_s\": 0.2, \"mode\": \"walk\"}";
  if (!data.is_array()) throw ConfigError(shape);
  const auto& items = data.array("footsteps");
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (!items[i].is_object()) throw ConfigError(shape);
    const std::string where = "footsteps[" + std::to_string(i) + "]";
    auto need = [&](const char* key) -> const json::Value& {
      const json::Value* v = items[i].find(key);
      if (v == nullptr) throw PlanError(where + ": missing " + key);
      return *v;
    };
    planner::FootstepSpec s;
    s.x_m = need("x_m").number(where + ".x_m");
    s.y_m = need("y_m").number(where + ".y_m");
    s.single_support_s = need("single_support_s").number(where + ".single_support_s");
    s.transition_s = need("transition_s").number(where + ".transition_s");
    const std::string& mode = need("mode").string(where + ".mode");
    if (mode != "walk" && mode != "run")
      throw PlanError(where + ".mode must be 'walk' or 'run', got '" + mode + "'");
    s.mode = mode == "run" ? Mode::run : Mode::walk;
    if (const json::Value* yaw = items[i].find("yaw_rad"); yaw != nullptr && !yaw->is_null())
      s.yaw_rad = yaw->number(where + ".yaw_rad");
    if (const json::Value* h = items[i].find("com_height_m"); h != nullptr && !h->is_null())
      s.com_height_m = h->number(where + ".com_height_m");
    planner::validate_spec(s, i);
    specs.push_back(s);
  }
  return specs;
}

}  // namespace ismpc::fmi
