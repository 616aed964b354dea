// magfilt-sim: runs one scene headless, in-process, and writes what magfiltd stores:
// DIR/scene.json (the scene as run, --set applied), DIR/samples.csv (append-only, one
// flushed row per sample with its seq, so that a reader such as magfiltd's Slurm
// executor can follow it while the run goes on), DIR/result.json, DIR/particles.csv.
// `magfilt import DIR` loads such a directory into magfiltd.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>

#include "core/api.h"
#include "io/csv.h"
#include "io/proto_json.h"
#include "io/scene_json.h"
#include "version/version.h"

namespace {

// samples.csv written as the run goes; a progress line to stderr now and then.
class FileSink : public magfilt::RunSink {
 public:
  explicit FileSink(std::ofstream& out) : out_(out) {
    out_ << magfilt::io::samples_csv_header() << std::flush;
  }
  void on_sample(const magfilt::v1::Sample& sample) override {
    // seq numbered as the daemon numbers it.
    magfilt::v1::Sample s = sample;
    s.set_seq(++seq_);
    // flushed per row: whole rows reach the file as they are made (a reader takes only
    // lines that end in a newline).
    out_ << magfilt::io::samples_csv_row(s) << std::flush;
    if (seq_ % 20 == 1) {
      std::fprintf(stderr, "t=%.4g s  V/A=%.4g m  h_cake=%.4g m  u=%.4g m/s  eps=%.4f\n", s.t_s(),
                   s.specific_filtrate_m3_per_m2(), s.cake_height_m(),
                   s.filtrate_velocity_m_per_s(), s.cake_porosity());
    }
  }

 private:
  std::ofstream& out_;
  int64_t seq_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  namespace sio = magfilt::io;
  CLI::App app{"magfilt-sim: run a magfilt scene headless"};
  std::string scene_path, out_dir;
  std::vector<std::string> sets;
  bool explain = false;
  app.add_option("scene", scene_path, "scene file (JSON)")->required();
  app.add_option("--out", out_dir, "output directory (created)");
  app.add_option("--set", sets, "override a scene field: PATH=VALUE (repeatable)");
  app.add_flag("--explain", explain, "print the compiled model and exit");
  app.set_version_flag("--version", magfilt::build_version());
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  magfilt::v1::Scene scene;
  try {
    scene = sio::load_scene_file(scene_path, sets);
  } catch (const sio::SceneError& e) {
    std::cerr << "magfilt-sim: " << e.what() << "\n";
    return 2;
  }
  if (explain) {
    try {
      std::cout << magfilt::explain_scene(scene);
      return 0;
    } catch (const std::invalid_argument& e) {
      std::cerr << "magfilt-sim: " << e.what() << "\n";
      return 2;
    }
  }
  if (out_dir.empty()) {
    std::cerr << "magfilt-sim: --out DIR is required (unless --explain)\n";
    return 2;
  }
  auto errors = magfilt::validate_scene(scene);
  if (!errors.empty()) {
    std::cerr << "magfilt-sim: " << magfilt::join_field_errors(errors) << "\n";
    return 2;
  }

  // an unwritable output directory is bad input, found before the run starts
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  std::ofstream samples(out_dir + "/samples.csv");
  if (ec || !samples) {
    std::cerr << "magfilt-sim: --out " << out_dir << ": cannot write there"
              << (ec ? " (" + ec.message() + ")" : std::string()) << "\n";
    return 2;
  }
  {
    std::ofstream scene_out(out_dir + "/scene.json");
    scene_out << sio::to_json(scene, true) << "\n";
    if (!scene_out) {
      std::cerr << "magfilt-sim: --out " << out_dir << ": cannot write scene.json\n";
      return 2;
    }
  }
  FileSink sink(samples);
  magfilt::RunOutcome out = magfilt::run_scene(scene, sink);
  samples.close();

  std::ofstream result(out_dir + "/result.json");
  result << sio::to_json(out.result, true) << "\n";
  std::ofstream particles(out_dir + "/particles.csv");
  particles << sio::particles_csv_header();
  for (const auto& p : out.particles) particles << sio::particles_csv_row(p);
  if (!result || !particles) {
    std::cerr << "magfilt-sim: cannot write into " << out_dir << "\n";
    return 1;
  }

  switch (out.status) {
    case magfilt::RunOutcome::Status::kSucceeded:
      std::cerr << "magfilt-sim: done: " << out.result.stop_reason()
                << " at t = " << out.result.t_end_s() << " s, " << out.result.steps()
                << " steps; wrote " << out_dir << "/{samples.csv,result.json,particles.csv}\n";
      return 0;
    case magfilt::RunOutcome::Status::kCancelled:
      std::cerr << "magfilt-sim: cancelled\n";
      return 1;
    case magfilt::RunOutcome::Status::kFailed:
      break;
  }
  std::cerr << "magfilt-sim: FAILED: " << out.error << "\n";
  return 1;
}
