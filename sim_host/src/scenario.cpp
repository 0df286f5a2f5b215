#include "eta/sim/scenario.hpp"

#include "eta/config.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace eta::sim {
namespace {

constexpr const char* kPaperText =
#include "paper_scenario.inc"
    ;

bool finite(double v) { return std::isfinite(v); }

}  // namespace

Point2d ScenarioTarget::at(double time, double tau) const {
  double travel = speed * (time - (appear - 1) * tau);
  if (travel <= 0 || path.size() == 1) return path.front();
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double dx = path[i + 1].x - path[i].x, dy = path[i + 1].y - path[i].y;
    const double len = std::sqrt(dx * dx + dy * dy);
    if (travel <= len && len > 0) return Point2d{path[i].x + dx * travel / len, path[i].y + dy * travel / len};
    travel -= len;
  }
  return path.back();
}

namespace {

/// The rest of the line as numbers. @return false on a token that is not one.
bool read_numbers(std::istringstream& ls, std::vector<double>& v) {
  std::string tok;
  while (ls >> tok) {
    char* end = nullptr;
    const double d = std::strtod(tok.c_str(), &end);
    if (end == tok.c_str() || *end != '\0') return false;
    v.push_back(d);
  }
  return true;
}

/// X0 Y0 X1 Y1 into r. @return empty, else the error.
std::string read_rect(std::istringstream& ls, Rect2d& r) {
  std::vector<double> v;
  if (!read_numbers(ls, v) || v.size() != 4) return "expected X0 Y0 X1 Y1";
  for (double d : v) {
    if (!finite(d)) return "not a finite number";
  }
  r = Rect2d{{v[0], v[1]}, {v[2], v[3]}};
  if (!(r.lo.x < r.hi.x && r.lo.y < r.hi.y)) return "lower-left must be below and left of upper-right";
  return "";
}

/// "weights auto" or four non-negative integers (the rest of `line` after the keyword). @return empty, else the error.
std::string read_weights(std::istringstream& ls, const std::string& line, model::Weights& w) {
  std::string tok;
  if (ls >> tok && tok == "auto") {
    w = model::Weights{};
    return "";
  }
  ls.clear();
  ls.str(line.substr(line.find("weights") + 7));
  std::vector<double> v;
  if (!read_numbers(ls, v) || v.size() != 4) return "weights: expected 'auto' or four integers";
  for (double d : v) {
    if (!finite(d) || d < 0 || d != std::floor(d) || d > 1e15) return "weights: expected non-negative integers";
  }
  w = model::Weights{static_cast<std::int64_t>(v[0]), static_cast<std::int64_t>(v[1]), static_cast<std::int64_t>(v[2]),
                     static_cast<std::int64_t>(v[3])};
  return "";
}

/// "robot ID X Y SPEED SENSING COMM" into s. @return empty, else the error.
std::string read_robot(std::istringstream& ls, Scenario& s) {
  std::vector<double> v;
  if (!read_numbers(ls, v) || v.size() != 6) return "robot: expected ID X Y SPEED SENSING COMM";
  for (double d : v) {
    if (!finite(d)) return "robot: not a finite number";
  }
  if (v[0] < 0 || v[0] > 65534 || v[0] != std::floor(v[0])) return "robot: ID must be an integer in [0, 65534]";
  if (v[3] < 0) return "robot: negative speed";
  if (v[4] <= 0 || v[5] <= 0) return "robot: ranges must be positive";
  for (const auto& r : s.robots) {
    if (r.id == v[0]) return "robot: duplicate id " + std::to_string(r.id);
  }
  s.robots.push_back(ScenarioRobot{static_cast<std::uint16_t>(v[0]), Point2d{v[1], v[2]}, v[3], v[4], v[5]});
  return "";
}

/// "target ID REQUIRED SPEED APPEAR LEAVE X Y [X Y ...]" into s. @return empty, else the error.
std::string read_target(std::istringstream& ls, Scenario& s) {
  std::string tok[5];
  for (auto& t : tok) {
    if (!(ls >> t)) return "target: expected ID REQUIRED SPEED APPEAR LEAVE X Y [X Y ...]";
  }
  std::vector<double> v;
  if (!read_numbers(ls, v) || v.size() < 2 || v.size() % 2 != 0) return "target: expected waypoints as X Y pairs";
  ScenarioTarget t;
  char* end = nullptr;
  const long id = std::strtol(tok[0].c_str(), &end, 10);
  if (*end != '\0' || id < 0 || id > 255) return "target: ID must be an integer in [0, 255]";
  const long req = std::strtol(tok[1].c_str(), &end, 10);
  if (*end != '\0' || req < 1 || req > 255) return "target: REQUIRED must be an integer in [1, 255]";
  t.speed = std::strtod(tok[2].c_str(), &end);
  if (*end != '\0' || !finite(t.speed) || t.speed < 0) return "target: SPEED must be a number >= 0";
  const long appear = std::strtol(tok[3].c_str(), &end, 10);
  if (*end != '\0' || appear < 1 || appear > 1000000) return "target: APPEAR must be a step in [1, 1000000]";
  long leave = -1;
  if (tok[4] != "-") {
    leave = std::strtol(tok[4].c_str(), &end, 10);
    if (*end != '\0' || leave <= appear || leave > 1000001) return "target: LEAVE must be '-' or a step after APPEAR";
  }
  t.id = static_cast<std::uint8_t>(id);
  t.required = static_cast<std::uint8_t>(req);
  t.appear = static_cast<int>(appear);
  t.leave = static_cast<int>(leave);
  for (std::size_t i = 0; i < v.size(); i += 2) {
    if (!finite(v[i]) || !finite(v[i + 1])) return "target: not a finite number";
    t.path.push_back(Point2d{v[i], v[i + 1]});
  }
  for (const auto& o : s.targets) {
    if (o.id == t.id) return "target: duplicate id " + std::to_string(o.id);
  }
  s.targets.push_back(t);
  return "";
}

/// Where each robot, target and obstacle was given (line numbers), for the checks at the end.
struct Lines {
  std::vector<int> robot, target, obstacle;
};

/// One line after the header (its keyword read into key). @return empty, else the error.
std::string read_line(const std::string& key, std::istringstream& ls, const std::string& line, int n, Scenario& s, Lines& lines) {
  if (key == "box") {
    const std::string e = read_rect(ls, s.box);
    return e.empty() ? "" : "box: " + e;
  }
  if (key == "tau") {
    std::vector<double> v;
    if (!read_numbers(ls, v) || v.size() != 1 || !finite(v[0]) || v[0] <= 0) return "tau: expected one positive number";
    s.tau = v[0];
    return "";
  }
  if (key == "k") {
    std::vector<double> v;
    if (!read_numbers(ls, v) || v.size() != 1 || v[0] < 1 || v[0] > 64 || v[0] != std::floor(v[0])) {
      return "k: expected an integer in [1, 64]";
    }
    s.k = static_cast<int>(v[0]);
    return "";
  }
  if (key == "weights") return read_weights(ls, line, s.weights);
  if (key == "obstacle" || key == "explored") {
    Rect2d r;
    const std::string e = read_rect(ls, r);
    if (!e.empty()) return key + ": " + e;
    (key == "obstacle" ? s.obstacles : s.explored).push_back(r);
    if (key == "obstacle") lines.obstacle.push_back(n);
    return "";
  }
  if (key == "robot") {
    const std::string e = read_robot(ls, s);
    if (e.empty()) lines.robot.push_back(n);
    return e;
  }
  if (key == "target") {
    const std::string e = read_target(ls, s);
    if (e.empty()) lines.target.push_back(n);
    return e;
  }
  return "unknown keyword '" + key + "'";
}

/// Everything in the box (which any line may give), robots outside obstacles. @return empty,
/// else the error with the line it concerns.
std::string check_placement(const Scenario& s, const Lines& lines) {
  auto at = [](int given, const std::string& what) { return "line " + std::to_string(given) + ": " + what; };
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const auto& r = s.robots[i];
    if (!s.box.contains(r.start)) return at(lines.robot[i], "robot " + std::to_string(r.id) + " starts outside the box");
    for (std::size_t k = 0; k < s.obstacles.size(); ++k) {
      if (s.obstacles[k].interior_contains(r.start)) {
        return at(lines.robot[i],
                  "robot " + std::to_string(r.id) + " starts inside the obstacle of line " + std::to_string(lines.obstacle[k]));
      }
    }
  }
  for (std::size_t i = 0; i < s.targets.size(); ++i) {
    for (const auto& p : s.targets[i].path) {
      if (!s.box.contains(p)) return at(lines.target[i], "target " + std::to_string(s.targets[i].id) + " has a waypoint outside the box");
    }
  }
  return "";
}

}  // namespace

std::string parse_scenario(const std::string& text, Scenario& out) {
  Scenario s;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  bool header = false;
  Lines lines;
  auto fail = [&n](const std::string& what) { return "line " + std::to_string(n) + ": " + what; };
  while (std::getline(in, line)) {
    ++n;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream ls(line);
    std::string key;
    if (!(ls >> key)) continue;
    if (!header) {
      int version = 0;
      if (key != "eta-scenario" || !(ls >> version)) return fail("expected 'eta-scenario 1'");
      if (version != 1) return fail("unsupported format version " + std::to_string(version));
      header = true;
      continue;
    }
    const std::string e = read_line(key, ls, line, n, s, lines);
    if (!e.empty()) return fail(e);
  }
  if (!header) return "line 1: empty scenario (expected 'eta-scenario 1')";
  if (s.robots.empty()) return "no robot";
  const std::string placed = check_placement(s, lines);
  if (!placed.empty()) return placed;
  s.name = "file";
  out = s;
  return "";
}

std::string load_scenario(const std::string& path, Scenario& out) {
  std::ifstream f(path);
  if (!f) return path + ": cannot open";
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string e = parse_scenario(ss.str(), out);
  if (!e.empty()) return path + ": " + e;
  out.name = path;
  return "";
}

const char* paper_scenario_text() { return kPaperText; }

std::string load_scenario_arg(const std::string& arg, Scenario& out) {
  if (arg.rfind("generated:", 0) == 0) {
    // generated:ROBOTS[:SEED]
    const std::string spec = arg.substr(10);
    const std::size_t colon = spec.find(':');
    const std::string n = spec.substr(0, colon), seed = colon == std::string::npos ? "1" : spec.substr(colon + 1);
    const auto digits = [](const std::string& v) {
      return !v.empty() && v.size() <= 9 && v.find_first_not_of("0123456789") == std::string::npos;
    };
    if (!digits(n) || !digits(seed) || std::stoul(n) < 2 || std::stoul(n) > 4096) {
      return "generated:ROBOTS[:SEED] needs 2..4096 robots and a decimal seed, got '" + arg + "'";
    }
    out = generated_scenario(std::stoul(n), std::stoull(seed));
    return "";
  }
  if (arg.rfind("random:", 0) == 0) return random_scenario_arg(arg.substr(7), out);
  if (arg != "paper") return load_scenario(arg, out);
  const std::string e = parse_scenario(kPaperText, out);
  if (!e.empty()) return "paper (built in): " + e;
  out.name = "paper";
  return "";
}

Scenario generated_scenario(std::size_t robots, std::uint64_t seed) {
  std::uint64_t state = seed * 0x9E3779B97F4A7C15ull + 1;
  auto next = [&state]() {  // SplitMix64
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * (1.0 / 9007199254740992.0);
  };
  Scenario s;
  s.name = "generated-" + std::to_string(robots);
  const double side = 12.0 * std::sqrt(static_cast<double>(robots) / 8.0);
  s.box = Rect2d{{0, 0}, {side, side}};
  s.tau = 4;
  s.k = 4;
  const std::size_t obstacles = std::min<std::size_t>(kMaxObstacles, std::max<std::size_t>(1, robots / 8));
  for (std::size_t k = 0; k < obstacles; ++k) {
    const double x = 1 + next() * (side - 4), y = 1 + next() * (side - 4);
    s.obstacles.push_back(Rect2d{{x, y}, {x + 2, y + 2}});
  }
  // Robots in clusters of 4 on a grid of cells, each cluster within radio range.
  const auto cells = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>((robots + 3) / 4))));
  const double cell = side / static_cast<double>(cells);
  for (std::size_t i = 0; i < robots; ++i) {
    const std::size_t c = i / 4;
    for (int attempt = 0; attempt < 100; ++attempt) {
      const Point2d p{(static_cast<double>(c % cells) + 0.3 + 0.4 * next()) * cell,
                (static_cast<double>(c / cells) + 0.3 + 0.4 * next()) * cell};
      bool free = s.box.contains(p);
      for (const auto& o : s.obstacles) free = free && !(p.x >= o.lo.x - 0.1 && p.x <= o.hi.x + 0.1 && p.y >= o.lo.y - 0.1 && p.y <= o.hi.y + 0.1);
      if (!free && attempt < 99) continue;
      if (!free) break;
      s.robots.push_back(ScenarioRobot{static_cast<std::uint16_t>(i), p, 1 + next(), 1 + next(), 4});
      break;
    }
  }
  const std::size_t targets = std::min<std::size_t>(32, std::max<std::size_t>(1, 3 * robots / 4));
  for (std::size_t k = 0; k < targets; ++k) {
    ScenarioTarget t;
    t.id = static_cast<std::uint8_t>(k + 1);
    t.required = next() < 0.2 ? 2 : 1;
    t.speed = 0.1 + 0.4 * next();
    t.path = {Point2d{next() * side, next() * side}, Point2d{next() * side, next() * side}};
    s.targets.push_back(t);
  }
  return s;
}

namespace {
/// SplitMix64 -> uniform [0, 1).
struct Draw {
  std::uint64_t state;
  double next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * (1.0 / 9007199254740992.0);
  }
  double range(double lo, double hi) { return lo + (hi - lo) * next(); }
  int integer(int lo, int hi) { return lo + static_cast<int>(next() * (hi - lo + 1) * 0.999999999); }
};
}  // namespace

std::string random_scenario(std::uint64_t seed, const RandomScenarioOptions& o, Scenario& out) {
  Draw d{seed * 0xD1B54A32D192ED03ull + 7};
  const int robots = o.robots >= 0 ? o.robots : d.integer(8, 12);
  const double width = o.width > 0 ? o.width : d.range(13, 26);
  const double height = o.height > 0 ? o.height : d.range(13, 28);
  const int obstacles = o.obstacles >= 0 ? o.obstacles : d.integer(0, 3);
  const int targets = o.targets >= 0 ? o.targets : d.integer(4, 10);
  const int layout = o.layout >= 0 ? o.layout : d.integer(0, 1);
  const int required = o.required >= 1 ? o.required : d.integer(1, 2);
  if (robots < 1 || robots > static_cast<int>(kMaxRobots) * 64) return "random: robots must be in [1, " + std::to_string(kMaxRobots * 64) + "]";
  if (!(width >= 6 && width <= 1000 && height >= 6 && height <= 1000)) return "random: width and height must be in [6, 1000] m";
  // More than the planners' stores hold is allowed: that is the world-stress suite's business.
  if (obstacles < 0 || obstacles > 256) return "random: obstacles must be in [0, 256]";
  if (targets < 0 || targets > 255) return "random: targets must be in [0, 255]";
  if (required < 1 || required > 8) return "random: required must be in [1, 8]";
  if (o.explored < 0 || o.explored > 256) return "random: explored must be in [0, 256]";
  Scenario s;
  s.name = "random-" + std::to_string(seed);
  s.box = Rect2d{{0, 0}, {width, height}};
  s.tau = 4;
  s.k = 4;
  for (int k = 0; k < obstacles; ++k) {
    for (int attempt = 0; attempt < 200; ++attempt) {
      const double w = d.range(2, 3), h = d.range(2, 3);
      const double x = d.range(1, width - 1 - w), y = d.range(1, height - 1 - h);
      const Rect2d r{{x, y}, {x + w, y + h}};
      bool apart = true;
      for (const auto& q : s.obstacles) apart = apart && (r.lo.x > q.hi.x + 1 || q.lo.x > r.hi.x + 1 || r.lo.y > q.hi.y + 1 || q.lo.y > r.hi.y + 1);
      if (apart) {
        s.obstacles.push_back(r);
        break;
      }
    }
  }
  auto free = [&s](const Point2d& p) {
    if (!s.box.contains(p)) return false;
    for (const auto& q : s.obstacles) {
      if (p.x >= q.lo.x - 0.1 && p.x <= q.hi.x + 0.1 && p.y >= q.lo.y - 0.1 && p.y <= q.hi.y + 0.1) return false;
    }
    return true;
  };
  // Clustered: a 4 x 4 m corner patch (all in radio range of each other); spread: anywhere.
  const double cw = layout == 0 ? std::min(4.0, width) : width, ch = layout == 0 ? std::min(4.0, height) : height;
  for (int i = 0; i < robots; ++i) {
    Point2d p{0, 0};
    bool placed = false;
    for (int attempt = 0; attempt < 1000 && !placed; ++attempt) {
      p = Point2d{d.range(0.2, cw - 0.2), d.range(0.2, ch - 0.2)};
      placed = free(p);
    }
    if (!placed) return "random: no free start position for robot " + std::to_string(i);
    s.robots.push_back(ScenarioRobot{static_cast<std::uint16_t>(i), p, d.range(1, 2), d.range(1, 2), 4});
  }
  for (int k = 0; k < targets; ++k) {
    ScenarioTarget t;
    t.id = static_cast<std::uint8_t>(k + 1);
    t.required = static_cast<std::uint8_t>(d.integer(1, required));
    t.speed = d.range(0.1, 0.5);
    t.path = {Point2d{d.range(0, width), d.range(0, height)}, Point2d{d.range(0, width), d.range(0, height)}};
    if (o.churn) {  // appears in steps 1..20 and leaves 5..30 steps later
      t.appear = d.integer(1, 20);
      t.leave = t.appear + d.integer(5, 30);
    }
    s.targets.push_back(t);
  }
  for (int k = 0; k < o.explored; ++k) {  // 1..2 m squares of initially explored ground
    const double side = d.range(1, 2);
    const double x = d.range(0, width - side), y = d.range(0, height - side);
    s.explored.push_back(Rect2d{{x, y}, {x + side, y + side}});
  }
  out = std::move(s);
  return "";
}

std::string random_scenario_arg(const std::string& spec, Scenario& out) {
  const auto digits = [](const std::string& v) {
    return !v.empty() && v.size() <= 9 && v.find_first_not_of("0123456789") == std::string::npos;
  };
  const std::size_t colon = spec.find(':');
  const std::string seed = spec.substr(0, colon);
  if (!digits(seed)) return "random:SEED[:key=value,...] needs a decimal seed, got '" + spec + "'";
  RandomScenarioOptions o;
  std::string rest = colon == std::string::npos ? "" : spec.substr(colon + 1);
  while (!rest.empty()) {
    const std::size_t comma = rest.find(',');
    const std::string kv = rest.substr(0, comma);
    rest = comma == std::string::npos ? "" : rest.substr(comma + 1);
    const std::size_t eq = kv.find('=');
    const std::string key = kv.substr(0, eq), value = eq == std::string::npos ? "" : kv.substr(eq + 1);
    if (key == "layout") {
      if (value != "clustered" && value != "spread") return "random: layout must be clustered or spread, got '" + value + "'";
      o.layout = value == "spread" ? 1 : 0;
      continue;
    }
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || !std::isfinite(v)) return "random: '" + kv + "' needs a number";
    const bool whole = v == std::floor(v) && v >= 0 && v <= 1e6;
    if (key == "width" || key == "height") {
      (key == "width" ? o.width : o.height) = v;
    } else if (key == "explored" && whole) {
      o.explored = static_cast<int>(v);
    } else if (key == "churn" && (v == 0 || v == 1)) {
      o.churn = v == 1;
    } else if ((key == "robots" || key == "obstacles" || key == "targets" || key == "required") && whole) {
      (key == "robots" ? o.robots : key == "obstacles" ? o.obstacles : key == "targets" ? o.targets : o.required) = static_cast<int>(v);
    } else {
      return "random: unknown key or bad value '" + kv +
             "' (robots, width, height, obstacles, targets, layout, required, explored, churn)";
    }
  }
  return random_scenario(std::stoull(seed), o, out);
}

std::string format_scenario(const Scenario& s) {
  std::ostringstream o;
  o.precision(17);
  o << "eta-scenario 1\n";
  o << "box " << s.box.lo.x << ' ' << s.box.lo.y << ' ' << s.box.hi.x << ' ' << s.box.hi.y << '\n';
  o << "tau " << s.tau << "\nk " << s.k << '\n';
  const auto& w = s.weights;
  if (w.automatic()) {
    o << "weights auto\n";
  } else {
    o << "weights " << w.alpha << ' ' << w.beta << ' ' << w.gamma << ' ' << w.delta << '\n';
  }
  for (const auto& r : s.obstacles) o << "obstacle " << r.lo.x << ' ' << r.lo.y << ' ' << r.hi.x << ' ' << r.hi.y << '\n';
  for (const auto& r : s.explored) o << "explored " << r.lo.x << ' ' << r.lo.y << ' ' << r.hi.x << ' ' << r.hi.y << '\n';
  for (const auto& r : s.robots) {
    o << "robot " << r.id << ' ' << r.start.x << ' ' << r.start.y << ' ' << r.speed << ' ' << r.sensing << ' ' << r.comm << '\n';
  }
  for (const auto& t : s.targets) {
    o << "target " << int(t.id) << ' ' << int(t.required) << ' ' << t.speed << ' ' << t.appear << ' ';
    if (t.leave < 0) {
      o << '-';
    } else {
      o << t.leave;
    }
    for (const auto& p : t.path) o << ' ' << p.x << ' ' << p.y;
    o << '\n';
  }
  return o.str();
}

}  // namespace eta::sim
