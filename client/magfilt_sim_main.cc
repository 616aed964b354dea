// magfilt-sim: runs one scene headless, in-process, and writes what magfiltd stores:
// DIR/scene.json (the scene as run, --set applied), DIR/samples.csv (append-only, one
// flushed row per sample with its seq, so that a reader such as magfiltd's Slurm
// executor can follow it while the run goes on), DIR/result.json, DIR/particles.csv,
// and the particle snapshots (output.snapshot_interval_s) as DIR/snapshots/NNNNNN.pb;
// with --vtk VDIR also as VTK files for ParaView (docs/visualisation.md).
// `magfilt import DIR` loads such a directory into magfiltd.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

#include <CLI/CLI.hpp>

#include "core/api.h"
#include "core/model/compile.h"
#include "io/csv.h"
#include "io/proto_json.h"
#include "io/scene_json.h"
#include "io/snapshot_files.h"
#include "io/vtk.h"
#include "version/version.h"

namespace {

// samples.csv written as the run goes; a progress line to stderr now and then.
class FileSink : public magfilt::RunSink {
 public:
  FileSink(std::ofstream& out, std::string dir, magfilt::io::VtkSeriesWriter* vtk)
      : out_(out), dir_(std::move(dir)), vtk_(vtk) {
    out_ << magfilt::io::samples_csv_header() << std::flush;
  }
  void on_snapshot(const magfilt::v1::Snapshot& snapshot) override {
    magfilt::io::write_snapshot_file(dir_, snapshot);
    if (vtk_) vtk_->add(snapshot);
  }
  // the liquid height of the first sample [m] (the box height of the VTK files)
  double initial_liquid_height() const { return h0_; }
  void on_sample(const magfilt::v1::Sample& sample) override {
    // seq numbered as the daemon numbers it.
    magfilt::v1::Sample s = sample;
    s.set_seq(++seq_);
    if (seq_ == 1) h0_ = s.liquid_height_m();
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
  std::string dir_;
  magfilt::io::VtkSeriesWriter* vtk_;
  int64_t seq_ = 0;
  double h0_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  namespace sio = magfilt::io;
  CLI::App app{"magfilt-sim: run a magfilt scene headless"};
  std::string scene_path, out_dir, vtk_dir;
  std::vector<std::string> sets;
  bool explain = false;
  app.add_option("scene", scene_path, "scene file (JSON)")->required();
  app.add_option("--out", out_dir, "output directory (created)");
  app.add_option("--vtk", vtk_dir,
                 "also write the snapshots as VTK files for ParaView into this directory "
                 "(snapshot_NNNNNN.vtp, snapshots.pvd, box.vtp)");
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
  // compiled once (its placement on the run's threads), the model then run as it is
  magfilt::Checked checked = magfilt::compile_for_run(scene);
  if (!checked.errors.empty()) {
    std::cerr << "magfilt-sim: " << magfilt::join_field_errors(checked.errors) << "\n";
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
  std::optional<magfilt::io::VtkSeriesWriter> vtk;
  // stale snapshots of an earlier run in the same directory would mix into this one
  std::filesystem::remove_all(out_dir + "/snapshots", ec);
  try {
    if (!vtk_dir.empty()) vtk.emplace(vtk_dir);
  } catch (const std::exception& e) {
    std::cerr << "magfilt-sim: --vtk " << e.what() << "\n";
    return 2;
  }
  FileSink sink(samples, out_dir, vtk ? &*vtk : nullptr);
  magfilt::RunOutcome out;
  try {
    out = magfilt::run_compiled(scene, *checked.model, sink);
  } catch (const std::exception& e) {
    std::cerr << "magfilt-sim: " << e.what() << "\n";
    return 1;
  }
  samples.close();
  if (vtk) {
    try {
      const double h = std::max(sink.initial_liquid_height(), vtk->top_m());
      vtk->finish(scene.domain().lx_m(), scene.domain().ly_m(), h);
      std::cerr << "magfilt-sim: wrote " << vtk->snapshots() << " snapshots to " << vtk_dir
                << "/snapshots.pvd (open it in ParaView) and the box to " << vtk_dir
                << "/box.vtp\n";
    } catch (const std::exception& e) {
      std::cerr << "magfilt-sim: --vtk " << e.what() << "\n";
      return 1;
    }
  }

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
