// usv_viewer: a web page on 127.0.0.1 that shows a hunt: live, following the run log while
// usv_recorder writes it, or as a replay of a finished run (play, pause, speed, slider).
#include <chrono>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <thread>

#include "run_feed.hpp"
#include "usv/cli/command_line.hpp"
#include "usv/cli/process.hpp"
#include "usv/cli/stop_signal.hpp"
#include "usv/record/log.hpp"
#include "viewer_server.hpp"

namespace usv {
namespace {

using std::chrono::milliseconds;

int runViewer(int argc, char** argv) {
  cli::installStopHandlers();
  return cli::runProcess("usv_viewer", [&] {
    cli::CommandLine cli("usv_viewer",
                         "Serves a page on 127.0.0.1 that shows a hunt: the map with true and expanded\n"
                         "obstacles, vessels and target with headings and trails, planned paths, virtual\n"
                         "points, the U-array and circles, the phase, sim time and speed-up, and each USV's\n"
                         "distance to the target. Live while usv_recorder writes the run log, a replay\n"
                         "(play, pause, speed, time slider) once the run has finished.");
    cli.option("run", "DIR", "run folder: shows DIR/run.db")
        .option("db", "FILE", "run log to show instead of --run DIR")
        .option("port", "N", "TCP port on 127.0.0.1 (0: any free port, printed)", "8765")
        .option("frame-period", "SECONDS", "sim time between the frames sent to the page", "0.1")
        .option("wait", "SECONDS",
                "wait this long for the log of a run that is starting (default: 60 with --exit-after-end, else none)")
        .option("exit-after-end", "SECONDS", "exit this long after the run has ended (default: serve until stopped)")
        .epilogue(
            "Open http://127.0.0.1:PORT/ in a browser. The page is plain HTML/JS served by this process.\n"
            "Reads the run log only (docs/recording.md); no DDS. docs/viewer.md has the HTTP API.\n");
    if (!cli.parse(cli::toArgs(argc, argv))) return 0;
    viewer::FeedOptions options;
    if (const auto db = cli.maybeText("db")) {
      options.log_path = *db;
    } else if (const auto run = cli.maybeText("run")) {
      options.log_path = (std::filesystem::path(*run) / record::kLogFileName).string();
    } else {
      throw cli::UsageError("usv_viewer: give --run DIR or --db FILE (see --help)");
    }
    const int port = static_cast<int>(cli.integer("port", 0, 65535));
    options.frame_period_ns = static_cast<std::int64_t>(cli.number("frame-period", 0.0, 60.0) * 1e9);
    std::optional<milliseconds> exit_after_end;
    if (cli.maybeText("exit-after-end")) {
      exit_after_end = milliseconds(static_cast<long>(cli.number("exit-after-end", 0.0, 86400.0) * 1000.0));
    }
    // Waiting for the log makes sense only for a run that is starting (run.sh --view starts
    // the viewer before the recorder); a finished run's folder without run.db never gets one.
    const bool follow_start = cli.maybeText("wait") || exit_after_end;
    const double wait_s = cli.maybeText("wait") ? cli.number("wait", 0.0, 86400.0) : 60.0;
    options.wait_for_log = milliseconds(static_cast<long>(wait_s * 1000.0));
    if (!follow_start) {
      const std::filesystem::path log(options.log_path);
      std::error_code error;
      if (!std::filesystem::exists(log, error)) {
        std::string why = options.log_path + " does not exist";
        const std::filesystem::path dir = log.parent_path().empty() ? "." : log.parent_path();
        if (!cli.maybeText("db") && !std::filesystem::is_directory(dir, error)) {
          why = dir.string() + " is not a folder";
        } else if (!cli.maybeText("db") && std::filesystem::exists(dir / "result.json", error)) {
          why += ": this run was not recorded (run.sh --no-record); usv_plot " + dir.string() +
                 " draws its figures from trajectory.csv";
        } else if (!cli.maybeText("db")) {
          why += ": not a run folder (run.sh writes run.db into runs/<scenario>-<date>-<time>/)";
        }
        throw std::runtime_error(why + "; to wait for a run that is starting, give --wait SECONDS");
      }
    }

    viewer::RunFeed feed(options);
    viewer::ViewerServer server(feed);
    const int bound = server.bind(port);
    if (bound < 0) {
      std::cerr << "usv_viewer: cannot listen on " << viewer::ViewerServer::kHost << ":" << port
                << " (in use? choose another with --port, or with run.sh --view: --view-port N)\n";
      return 1;
    }
    feed.start();
    std::thread serving([&server] { server.serve(); });
    std::cout << "viewer: " << options.log_path << " on http://" << viewer::ViewerServer::kHost << ":" << bound << "/"
              << std::endl;

    std::optional<std::chrono::steady_clock::time_point> ended_at;
    while (!cli::stopRequested()) {
      std::this_thread::sleep_for(milliseconds(100));
      if (!exit_after_end) continue;
      if (feed.ended() && !ended_at) ended_at = std::chrono::steady_clock::now();
      if (ended_at && std::chrono::steady_clock::now() - *ended_at >= *exit_after_end) break;
    }
    server.stop();
    serving.join();
    std::cout << "viewer: stopped; " << feed.frameCount() << " frame(s) of " << options.log_path << std::endl;
    return 0;
  });
}

}  // namespace
}  // namespace usv

int main(int argc, char** argv) { return usv::runViewer(argc, argv); }
