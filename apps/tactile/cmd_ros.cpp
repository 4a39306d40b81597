// tactile ros session: one live probing session over ROS 1 (doc/ros.md). Starts a ROS
// master on a free localhost port unless ROS_MASTER_URI answers, launches the nodes of
// libros as child processes (bag recorder, sensing node, simulated robot, probing node),
// waits for the probing node, stops everything it started (also on an error or Ctrl-C)
// and writes summary.json. Built with TACTILE_WITH_ROS; links no ROS library itself.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "report_util.hpp"
#include "simulation_options.hpp"
#include "tactile/eval/distance_stats.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/mesh_io.hpp"
#include "tactile/geom/mesh_query.hpp"
#include "tactile/geom/reference_surfaces.hpp"
#include "tactile/sense/grid_plan.hpp"
#include "tactile/sense/probing_simulator.hpp"

namespace tactile::cli {
namespace {

volatile std::sig_atomic_t g_interrupted = 0;
void on_signal(int) { g_interrupted = 1; }

struct SessionOptions {
  bool simulated = false;
  std::string surface = "3";
  std::string grid;
  double spacing = 20.0;  // mm: the thesis' grids (3 x 9 on surface 3)
  int rows = 0;
  int cols = 0;
  std::uint64_t seed = 1;
  double speed = 1.0;
  std::string record;
  int inject_faults = 0;   // --simulated-robot: NaN and out-of-order messages every N frames
  std::string drop_topic;  // --simulated-robot: a sensor topic left silent ...
  double drop_at = 0.0;    // ... from this simulated time (s)
  double drop_for = 1.0;   // ... for this long (s)
  double restart_master_after = 0.0;  // wall s into the probing (own master only; 0: never)
  // After the probing: adjust this many waypoints of a trajectory planned on the live
  // reconstruction (tactile_pressure_node; 0: no adjustment) with a saved policy or a
  // baseline controller.
  int adjust = 0;
  std::string adjust_policy;
  std::string adjust_controller = "integral";
  double adjust_period_s = 0.1;  // one control step (the env's period)
  std::string adjust_start;      // X,Y of the trajectory's first waypoint (empty: centred)
  // Then slide through the settled poses and classify the texture with this LSTM
  // (tactile_sliding_node; needs --adjust).
  std::string slide_model;
  std::string device_seed;                   // the simulated sliding module (empty: --seed)
  std::string baro_type = "fluid-pressure";  // or float32 (unstamped counts)
  std::string output;
  double timeout_s = 600.0;
};

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

bool port_answers(const std::string& host, int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return false;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  const std::string h = host == "localhost" ? "127.0.0.1" : host;
  bool ok = ::inet_pton(AF_INET, h.c_str(), &a.sin_addr) == 1 &&
            ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  ::close(fd);
  return ok;
}

int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    if (fd >= 0) ::close(fd);
    throw InputError("ros session", "no free localhost port for a ROS master");
  }
  const int port = ntohs(a.sin_port);
  ::close(fd);
  return port;
}

// "http://host:port/" -> host, port; false when it is not of that form.
bool parse_master_uri(const std::string& uri, std::string& host, int& port) {
  const std::string prefix = "http://";
  if (uri.rfind(prefix, 0) != 0) return false;
  const std::string rest = uri.substr(prefix.size());
  const auto colon = rest.find(':');
  if (colon == std::string::npos) return false;
  host = rest.substr(0, colon);
  port = std::atoi(rest.c_str() + colon + 1);
  return port > 0;
}

std::string find_program(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  std::size_t begin = 0;
  while (begin <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', begin), dirs.size());
    const std::filesystem::path p = std::filesystem::path(dirs.substr(begin, end - begin)) / name;
    if (::access(p.c_str(), X_OK) == 0) return p.string();
    begin = end + 1;
  }
  return {};
}

// The children of the session; each in its own process group, stopped with SIGINT (ROS
// nodes and rosmaster shut down cleanly on it), then SIGTERM, then SIGKILL.
class Children {
 public:
  ~Children() { stop_all(); }
  pid_t start(const std::string& name, const std::vector<std::string>& argv,
              const std::string& log) {
    const pid_t pid = ::fork();
    if (pid < 0) throw InputError("ros session", "cannot start " + name);
    if (pid == 0) {
      ::setpgid(0, 0);
      ::signal(SIGINT, SIG_DFL);  // a shell's background job inherits them ignored
      ::signal(SIGTERM, SIG_DFL);
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        ::dup2(fd, 1);
        ::dup2(fd, 2);
      }
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      ::execv(args[0], args.data());
      std::fprintf(stderr, "cannot run %s\n", args[0]);
      ::_exit(127);
    }
    ::setpgid(pid, pid);
    children_.push_back({name, pid, log});
    return pid;
  }
  // The exit status of a child that ended, or -1 while it runs.
  int poll(pid_t pid) {
    for (auto& c : children_) {
      if (c.pid != pid) continue;
      if (c.done) return c.status;
      int status = 0;
      if (::waitpid(pid, &status, WNOHANG) == pid) {
        c.done = true;
        c.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        return c.status;
      }
      return -1;
    }
    return -1;
  }
  // The first other child that has ended, for "exited early" messages.
  const std::string* ended_other(pid_t except) {
    for (auto& c : children_) {
      if (c.pid != except && poll(c.pid) >= 0) return &c.name;
    }
    return nullptr;
  }
  std::string log_of(const std::string& name) const {
    for (const auto& c : children_) {
      if (c.name == name) return c.log;
    }
    return {};
  }
  // Stops the children in the reverse order of their start.
  void stop_all() {
    for (auto it = children_.rbegin(); it != children_.rend(); ++it) stop(*it);
  }
  // Makes `name` the first child started, so that stop_all stops it last (the master).
  void move_to_front(const std::string& name) {
    std::stable_partition(children_.begin(), children_.end(),
                          [&](const Child& c) { return c.name == name; });
  }
  // Stops one child and forgets it (a restarted master is a new child).
  void stop_and_forget(const std::string& name) {
    for (auto it = children_.begin(); it != children_.end(); ++it) {
      if (it->name != name) continue;
      stop(*it);
      children_.erase(it);
      return;
    }
  }

 private:
  struct Child {
    std::string name;
    pid_t pid;
    std::string log;
    bool done = false;
    int status = -1;
  };
  std::vector<Child> children_;

  void stop(Child& c) {
    if (poll(c.pid) >= 0) return;
    for (const auto& [sig, wait_s] : {std::pair{SIGINT, 8.0}, std::pair{SIGTERM, 3.0}}) {
      if (poll(c.pid) >= 0) break;
      ::kill(-c.pid, sig);
      const double end = now_s() + wait_s;
      while (poll(c.pid) < 0 && now_s() < end) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
    if (poll(c.pid) < 0) {
      ::kill(-c.pid, SIGKILL);
      int status = 0;
      ::waitpid(c.pid, &status, 0);
      c.done = true;
    }
  }
};

std::string program_dir() {
  return std::filesystem::read_symlink("/proc/self/exe").parent_path().string();
}

// Latencies (s): count, median, 99th percentile (interpolated between ranks) and max.
nlohmann::json summarize(const std::vector<double>& v) {
  if (v.empty()) return nullptr;
  const eval::DistanceStats s = eval::compute_stats(v);
  return {{"count", s.count}, {"median", s.p50}, {"p99", s.p99}, {"max", s.max}};
}

int run_session(const SessionOptions& o) {
  if (!o.simulated && o.grid.empty()) {
    throw InputError("ros session", "the real arm needs --grid PLAN.json (or --simulated-robot)");
  }
  if (!o.drop_topic.empty()) {
    const std::vector<std::string> sensors = {"/imu/data_raw", "/imu/mag", "/joint_states",
                                              "/barometer"};
    if (!o.simulated) throw InputError("--drop-topic", "needs --simulated-robot");
    if (std::find(sensors.begin(), sensors.end(), o.drop_topic) == sensors.end()) {
      throw InputError("--drop-topic", "'" + o.drop_topic +
                                           "' is not one of /imu/data_raw, /imu/mag, "
                                           "/joint_states, /barometer");
    }
  }
  if (o.adjust > 0 && !std::filesystem::exists(program_dir() + "/tactile_pressure_node")) {
    throw InputError("--adjust", "tactile_pressure_node is not built (it needs TACTILE_WITH_ML)");
  }
  if (!o.adjust_start.empty()) parse_xy(o.adjust_start, "--adjust-start");  // fails early
  if (o.baro_type == "float32" && (!o.record.empty() || o.adjust > 0)) {
    throw InputError("--baro-type",
                     "float32 works for the probing alone: the recorder and the "
                     "pressure and sliding nodes take the stamped FluidPressure");
  }
  if (!o.slide_model.empty()) {
    if (o.adjust < 2)
      throw InputError("--slide-model", "needs --adjust 2 or more (the poses to slide through)");
    if (!std::filesystem::is_directory(o.slide_model)) {
      throw InputError(o.slide_model, "not a texture model directory");
    }
  }
  const std::string rosmaster = find_program("rosmaster");
  const std::filesystem::path dir(o.output);
  std::filesystem::create_directories(dir / "logs");
  const std::string plan_path = (dir / "plan.json").string();
  const std::string truth_path = (dir / "truth.stl").string();
  geom::Mesh truth;
  sense::GridPlan plan;
  if (o.simulated) {
    truth = sense::place_on_table(geom::make_reference_surface(o.surface));
    plan = o.grid.empty() ? sense::centred_grid_plan(truth, o.spacing, o.rows, o.cols)
                          : sense::read_grid_plan(o.grid);
    geom::write_mesh(truth_path, truth);
  } else {
    plan = sense::read_grid_plan(o.grid);
  }
  sense::write_grid_plan(plan_path, plan);

  g_interrupted = 0;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  struct sigaction old_int {
  }, old_term{};
  ::sigaction(SIGINT, &sa, &old_int);
  ::sigaction(SIGTERM, &sa, &old_term);
  struct Restore {
    struct sigaction i, t;
    ~Restore() {
      ::sigaction(SIGINT, &i, nullptr);
      ::sigaction(SIGTERM, &t, nullptr);
    }
  } restore{old_int, old_term};

  Children children;
  // The master: ROS_MASTER_URI when it answers, else our own on a free port.
  std::string host;
  int port = 0;
  const char* env_uri = std::getenv("ROS_MASTER_URI");
  bool own_master = true;
  if (env_uri && parse_master_uri(env_uri, host, port) && port_answers(host, port)) {
    own_master = false;
  }
  std::string uri = env_uri ? env_uri : "";
  if (own_master) {
    if (rosmaster.empty()) {
      throw InputError("ros session",
                       "rosmaster not found on PATH (apt-get install python3-rosmaster)");
    }
    port = free_port();
    uri = "http://127.0.0.1:" + std::to_string(port) + "/";
    ::setenv("ROS_MASTER_URI", uri.c_str(), 1);
    ::setenv("ROS_IP", "127.0.0.1", 1);
    ::setenv("ROS_LOG_DIR", (dir / "logs").c_str(), 1);
    ::setenv("ROS_HOME", (dir / "logs").c_str(), 1);
  }
  // Our own master, on `port`; waits until it answers.
  auto start_master = [&](const std::string& log) {
    children.start("rosmaster", {rosmaster, "--core", "-p", std::to_string(port)},
                   (dir / "logs" / log).string());
    const double end = now_s() + 30.0;
    while (!port_answers("127.0.0.1", port) && now_s() < end && !g_interrupted) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    if (!port_answers("127.0.0.1", port)) {
      throw InputError("ROS master",
                       "rosmaster did not answer on port " + std::to_string(port) + " within 30 s");
    }
  };
  if (own_master) start_master("rosmaster.log");
  if (o.restart_master_after > 0 && !own_master) {
    throw InputError("--restart-master-after", "only for a master the session starts itself");
  }
  std::printf("ROS master %s%s\n", uri.c_str(), own_master ? " (started)" : "");

  const std::string bin = program_dir();
  auto node = [&](const std::string& name) { return bin + "/tactile_" + name; };
  const std::string logs = (dir / "logs").string();
  int subscribers = 1;
  if (!o.record.empty()) {
    std::filesystem::create_directories(std::filesystem::absolute(o.record).parent_path());
    children.start("bag_recorder", {node("bag_recorder"), "-o", o.record},
                   logs + "/bag_recorder.log");
    subscribers = 2;
  }
  children.start("sensing_node",
                 {node("sensing_node"), "--baro-type", o.baro_type, "--grid", plan_path,
                  "--contacts-out", (dir / "live_contacts.csv").string(), "--work-dir", logs},
                 logs + "/sensing_node.log");
  if (o.simulated) {
    std::vector<std::string> robot = {node("sim_robot"),
                                      "--surface",
                                      o.surface,
                                      "--seed",
                                      std::to_string(o.seed),
                                      "--speed",
                                      std::to_string(o.speed),
                                      "--subscribers",
                                      std::to_string(subscribers),
                                      "--module-offset",
                                      std::to_string(plan.module_offset),
                                      "--inject-faults",
                                      std::to_string(o.inject_faults)};
    if (!o.device_seed.empty()) robot.insert(robot.end(), {"--device-seed", o.device_seed});
    if (o.baro_type == "float32") robot.push_back("--baro-float32");
    if (!o.drop_topic.empty()) {
      robot.insert(robot.end(),
                   {"--drop-topic", o.drop_topic, "--drop-at", std::to_string(o.drop_at),
                    "--drop-for", std::to_string(o.drop_for)});
    }
    children.start("sim_robot", robot, logs + "/sim_robot.log");
  }
  // Simulated: the truth is known, so the marker shows the reconstruction's signed error.
  std::vector<std::string> probing_args = {node("probing_node"), "--grid", plan_path, "-o",
                                           o.output};
  if (o.simulated) probing_args.insert(probing_args.end(), {"--truth", truth_path});
  const double start = now_s();
  // Runs one node to its end (`tick` on every poll); throws when it fails, another child
  // ends first, or the session's time is up. Every child stays running (stop_all at the
  // end or on the way out).
  auto run_to_end = [&](const std::string& name, const std::vector<std::string>& args,
                        const std::function<void()>& tick) {
    const pid_t pid = children.start(name, args, logs + "/" + name + ".log");
    int code = -1;
    while ((code = children.poll(pid)) < 0) {
      if (tick) tick();
      if (g_interrupted) throw InputError("ros session", "interrupted; stopped every node");
      if (const std::string* other = children.ended_other(pid)) {
        throw InputError("ros session",
                         *other + " exited early (see " + children.log_of(*other) + ")");
      }
      if (now_s() - start > o.timeout_s) {
        throw InputError("ros session", "no end within " + std::to_string(o.timeout_s) + " s");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    if (code != 0) {
      throw InputError("ros session", "the " + name + " failed (exit " + std::to_string(code) +
                                          ", see " + children.log_of(name) + ")");
    }
    children.stop_and_forget(name);  // it has ended: not an early exit of the next one
  };
  int master_restarts = 0;
  run_to_end("probing_node", probing_args, [&] {
    if (o.restart_master_after > 0 && master_restarts == 0 &&
        now_s() - start > o.restart_master_after) {
      // The robustness test: the master goes away for a second and comes back empty.
      std::printf("restarting the ROS master\n");
      children.stop_and_forget("rosmaster");
      std::this_thread::sleep_for(std::chrono::seconds(1));
      start_master("rosmaster_restarted.log");
      children.move_to_front("rosmaster");  // stopped last again, after the nodes
      ++master_restarts;
    }
  });
  const double wall = now_s() - start;
  // The bag and the sensing node cover the probing: the adjustment's presses and the slide
  // would be contacts to an offline replay of the bag.
  children.stop_and_forget("bag_recorder");
  children.stop_and_forget("sensing_node");
  if (o.adjust > 0) {
    std::vector<std::string> args = {node("pressure_node"),
                                     "--contacts",
                                     (dir / "contacts.csv").string(),
                                     "--count",
                                     std::to_string(o.adjust),
                                     "--module-offset",
                                     std::to_string(plan.module_offset),
                                     "--period",
                                     std::to_string(o.adjust_period_s),
                                     "-o",
                                     o.output};
    if (o.simulated) args.insert(args.end(), {"--truth-surface", o.surface});
    if (!o.adjust_start.empty()) args.insert(args.end(), {"--start", o.adjust_start});
    if (o.adjust_policy.empty()) {
      args.insert(args.end(), {"--controller", o.adjust_controller});
    } else {
      args.insert(args.end(), {"--policy", o.adjust_policy});
    }
    run_to_end("pressure_node", args, {});
  }
  if (!o.slide_model.empty()) {
    run_to_end(
        "sliding_node",
        {node("sliding_node"), "--adjusted", (dir / "adjusted.json").string(), "--model",
         o.slide_model, "--module-offset", std::to_string(plan.module_offset), "-o", o.output},
        {});
  }
  children.stop_all();  // the recorder closes the bag

  nlohmann::json probing_report;
  std::ifstream((dir / "probing.json").string()) >> probing_report;
  std::vector<double> latencies = probing_report.at("contact_to_published_s");
  std::vector<double> processing = probing_report.at("processing_s");
  nlohmann::json summary = {
      {"master", uri},
      {"simulated_robot", o.simulated},
      {"grid", {{"rows", plan.rows}, {"cols", plan.cols}, {"spacing_mm", plan.spacing}}},
      {"contacts", probing_report.at("contacts")},
      {"failures", probing_report.at("failures")},
      {"motions", probing_report.at("motions")},
      {"rejected_messages", probing_report.value("rejected_messages", nlohmann::json::object())},
      {"sensor_gaps", probing_report.value("sensor_gaps", nlohmann::json::array())},
      {"master_restarts", master_restarts},
      {"marker_colour", probing_report.value("marker_colour", nlohmann::json())},
      {"latency_s",
       {{"contact_to_published", summarize(latencies)},
        {"detection_processing", summarize(processing)},
        {"what",
         "contact_to_published: wall time from the arrival of a contact's first frame "
         "at the sensing node to its publication (includes the hold and retreat the "
         "detection needs); detection_processing: bag write + extraction per motion"}}},
      {"wall_s", wall},
      {"outputs",
       {{"mesh", (dir / "surface.stl").string()},
        {"contacts", (dir / "contacts.csv").string()},
        {"plan", plan_path},
        {"bag", o.record}}}};
  if (o.adjust > 0) {
    nlohmann::json adjusted;
    std::ifstream((dir / "adjusted.json").string()) >> adjusted;
    summary["adjustment"] = adjusted.at("summary");
    summary["adjustment"]["controller"] = adjusted.at("controller");
    summary["adjustment"]["latency"] = adjusted.at("latency");
    summary["adjustment"]["wall_s"] = adjusted.at("wall_s");
    summary["outputs"]["adjusted"] = (dir / "adjusted.json").string();
    summary["outputs"]["trajectory_plan"] = (dir / "trajectory_plan.json").string();
  }
  if (!o.slide_model.empty()) {
    nlohmann::json sliding;
    std::ifstream((dir / "sliding.json").string()) >> sliding;
    summary["texture"] = {{"label", sliding.at("label")},
                          {"mean_probabilities", sliding.at("mean_probabilities")},
                          {"windows", sliding.at("windows")},
                          {"frames", sliding.at("frames")}};
    if (o.simulated) summary["texture"]["truth"] = o.surface;
    summary["outputs"]["texture"] = (dir / "texture.csv").string();
  }
  if (o.simulated) {
    const geom::Mesh mesh = geom::read_mesh((dir / "surface.stl").string());
    const geom::MeshQuery query(truth);
    std::vector<double> d;
    for (const auto& c : query.closest_points(mesh.vertices)) d.push_back(c.distance);
    double mean = 0.0;
    for (double x : d) mean += x;
    mean /= static_cast<double>(d.size());
    summary["truth"] = {{"surface", o.surface},
                        {"seed", o.seed},
                        {"mean_unsigned_c2m_mm", mean},
                        {"max_unsigned_c2m_mm", *std::max_element(d.begin(), d.end())},
                        {"what",
                         "distance of the reconstruction's vertices to the truth mesh (mm); the "
                         "octree C/M of `tactile eval` is the thesis' metric"}};
  }
  write_json((dir / "summary.json").string(), summary);
  std::printf(
      "%s contacts of %zu, %zu failures, %.1f s; wrote %s/{surface.stl, contacts.csv, "
      "plan.json, summary.json}\n",
      probing_report.at("contacts").dump().c_str(), plan.points.size(),
      probing_report.at("failures").size(), wall, o.output.c_str());
  return 0;
}

}  // namespace

Command add_ros_command(CLI::App& parent) {
  auto o = std::make_shared<SessionOptions>();
  CLI::App* ros = parent.add_subcommand("ros", "Live sessions over ROS 1 (doc/ros.md)");
  ros->require_subcommand(1);
  CLI::App* app = ros->add_subcommand(
      "session", "Probe a grid over ROS: master, nodes, bag, reconstruction, summary");
  app->add_flag("--simulated-robot", o->simulated,
                "the probing simulator stands in for the arm and the module");
  app->add_option("--surface", o->surface, "with --simulated-robot: the reference surface")
      ->capture_default_str();
  app->add_option("--grid", o->grid, "grid plan JSON (default with a simulated robot: centred)")
      ->check(CLI::ExistingFile);
  app->add_option("--spacing", o->spacing, "mm, the centred grid's spacing")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app->add_option("--rows", o->rows, "rows of the centred grid")->check(CLI::NonNegativeNumber);
  app->add_option("--cols", o->cols, "columns of the centred grid")->check(CLI::NonNegativeNumber);
  app->add_option("--seed", o->seed, "seed of the simulated sensors")->capture_default_str();
  app->add_option("--speed", o->speed, "simulated s per wall s (0: as fast as possible)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app->add_option("--record", o->record, "record the sensor topics into this bag");
  app->add_option("--inject-faults", o->inject_faults,
                  "with --simulated-robot: every N-th frame also send a NaN IMU and an "
                  "out-of-order barometer message, which the nodes must drop (0: none)")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  app->add_option("--drop-topic", o->drop_topic,
                  "with --simulated-robot: leave this sensor topic silent (from --drop-at for "
                  "--drop-for simulated s); the motions it overlaps are probed again");
  app->add_option("--drop-at", o->drop_at, "simulated s since the first frame")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app->add_option("--drop-for", o->drop_for, "simulated s")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app->add_option("--restart-master-after", o->restart_master_after,
                  "stop the session's own ROS master this many wall s into the probing and start "
                  "a fresh one on the same port (robustness tests; 0: never)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app->add_option("--adjust", o->adjust,
                  "then adjust this many waypoints of a trajectory planned on the live "
                  "reconstruction (tactile_pressure_node; 0: none)")
      ->check(CLI::Range(0, 100))
      ->capture_default_str();
  app->add_option("--adjust-policy", o->adjust_policy,
                  "a saved pressure policy for --adjust (default: the tuned integral baseline)");
  app->add_option("--adjust-controller", o->adjust_controller,
                  "without --adjust-policy: integral or proportional")
      ->capture_default_str();
  app->add_option("--adjust-period", o->adjust_period_s,
                  "s per control step of --adjust (the pressure env's 0.1 s)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app->add_option("--adjust-start", o->adjust_start,
                  "X,Y (mm, base frame) of the trajectory's first waypoint (default: centred on "
                  "the reconstruction)");
  app->add_option("--slide-model", o->slide_model,
                  "then slide through the settled poses and classify the texture with this LSTM "
                  "(tactile texture train; tactile_sliding_node)");
  app->add_option("--device-seed", o->device_seed,
                  "with --simulated-robot: seed of the sliding module's constants (MARG biases, "
                  "iron; default --seed), texture collect's --device-seed of the slide model")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--baro-type", o->baro_type,
                  "the barometer's messages: fluid-pressure (stamped) or float32 (unstamped "
                  "counts; the simulated robot sends them so, the sensing node stamps them)")
      ->check(CLI::IsMember({"fluid-pressure", "float32"}))
      ->capture_default_str();
  app->add_option("-o,--output", o->output, "output folder")->required();
  app->add_option("--timeout", o->timeout_s, "s for the whole session")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  return {app, [o] { return run_session(*o); }};
}

}  // namespace tactile::cli
