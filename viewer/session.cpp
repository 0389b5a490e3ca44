#include "viewer/session.h"

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace lw::viewer {

void save_session(const Session& s, const std::string& path) {
  nlohmann::json j;
  j["store"] = s.store;
  j["slice"] = s.slice;
  j["context_level"] = s.context_level;
  for (const QueryWindow& w : s.windows) {
    nlohmann::json o = {{"x", w.x}, {"y", w.y}, {"levels_up", w.levels_up}, {"keep", w.keep}, {"pinned", w.pinned}};
    if (w.own_limits) o["limits"] = {w.low, w.high};
    j["windows"].push_back(o);
  }
  if (s.windows.empty()) j["windows"] = nlohmann::json::array();
  j["display"] = {{"low", s.display.low}, {"high", s.display.high}, {"gamma", s.display.gamma},
                  {"colormap", s.display.colormap}, {"auto_contrast", s.auto_contrast},
                  {"interpolation", s.display.linear ? "linear" : "nearest"}, {"channels", s.display.channels}};
  j["linked"] = s.linked;
  j["one_to_one"] = s.one_to_one;
  j["difference"] = {s.diff_a, s.diff_b};
  j["swipe"] = {s.swipe_a, s.swipe_b, s.swipe_at};
  j["fps"] = s.fps;
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot write session");
  f << j.dump(2) << "\n";
}

Session load_session(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot read session");
  try {
    const nlohmann::json j = nlohmann::json::parse(f);
    Session s;
    s.store = j.value("store", "");
    s.slice = j.value("slice", 0);
    s.context_level = j.value("context_level", 2);
    for (const auto& w : j.value("windows", nlohmann::json::array())) {
      QueryWindow q;
      q.x = w.at("x").get<int>();
      q.y = w.at("y").get<int>();
      q.levels_up = w.value("levels_up", 1);
      q.keep = std::clamp(w.value("keep", 1.f), 0.001f, 1.f);
      q.pinned = w.value("pinned", -1);
      if (w.contains("limits")) {
        q.own_limits = true;
        q.low = w["limits"].at(0).get<float>();
        q.high = w["limits"].at(1).get<float>();
      }
      s.windows.push_back(q);
    }
    const nlohmann::json d = j.value("display", nlohmann::json::object());
    s.display.low = d.value("low", 0.f);
    s.display.high = d.value("high", 255.f);
    s.display.gamma = d.value("gamma", 1.f);
    s.display.colormap = d.value("colormap", "gray");
    s.auto_contrast = d.value("auto_contrast", false);
    const std::string interpolation = d.value("interpolation", "nearest");
    if (interpolation != "nearest" && interpolation != "linear")
      throw std::runtime_error(path + ": interpolation must be nearest or linear, got '" + interpolation + "'");
    s.display.linear = interpolation == "linear";
    s.display.channels = d.value("channels", std::vector<int>{});
    if (!s.display.channels.empty()) try {
        s.display.channels = parse_channels(format_channels(s.display.channels));  // one or three, none negative
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(path + ": " + e.what());
      }
    s.linked = j.value("linked", false);
    s.one_to_one = j.value("one_to_one", false);
    const auto diff = j.value("difference", nlohmann::json::array({-1, -1}));
    s.diff_a = diff.size() > 0 ? diff[0].get<int>() : -1;
    s.diff_b = diff.size() > 1 ? diff[1].get<int>() : -1;
    const auto swipe = j.value("swipe", nlohmann::json::array({-1, -1, 0.5}));
    s.swipe_a = swipe.size() > 0 ? swipe[0].get<int>() : -1;
    s.swipe_b = swipe.size() > 1 ? swipe[1].get<int>() : -1;
    s.swipe_at = swipe.size() > 2 ? std::clamp(swipe[2].get<float>(), 0.f, 1.f) : 0.5f;
    s.fps = j.value("fps", 4.f);
    return s;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": not a Lenswave session: " + e.what());
  }
}

}  // namespace lw::viewer
