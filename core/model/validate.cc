// validate.cc: range and cross-field checks of a scene, with the field path and the
// allowed range in every message. The ranges are the fields' (spec) options in
// scene.proto (core/model/scene_spec.h); this file adds when a range applies and the rules
// between fields.
#include <cmath>
#include <optional>

#include "core/api.h"
#include "core/format.h"
#include "core/model/compile.h"
#include "core/model/estimate.h"
#include "core/model/scene_spec.h"
#include "core/snapshot.h"
#include "core/utf8.h"

namespace magfilt {

namespace {

namespace pb = google::protobuf;
std::string num(double v) { return sig(v); }

struct Checker {
  const v1::Scene& scene;
  std::vector<FieldError>& out;
  void add(const std::string& path, const std::string& msg) { out.push_back({path, msg}); }
  // v in the interval; open ends say "(", closed "["; a lower bound of 0 with open end
  // reads "must be > 0".
  void in(const std::string& path, double v, double lo, double hi, bool lo_open, bool hi_open) {
    const bool ok =
        std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    if (ok) return;
    add(path, "must be in " + std::string(lo_open ? "(" : "[") + num(lo) + ", " + num(hi) +
                  (hi_open ? ")" : "]") + " (got " + num(v) + ")");
  }
  void positive(const std::string& path, double v, double hi) {
    if (std::isfinite(v) && v > 0 && v <= hi) return;
    if (!(v > 0))
      add(path, "must be > 0 (got " + num(v) + ")");
    else
      add(path, "must be in (0, " + num(hi) + "] (got " + num(v) + ")");
  }
  // v against the field's spec: 0 passes where it means a default; a range (0, hi] without
  // a default reads "must be > 0"; `max` replaces the bound of a max_field.
  void range(const std::string& path, double v, const v1::FieldSpec& s,
             std::optional<double> max = {}) {
    if (v == 0 && spec::zero_is_default(s)) return;
    const double lo = s.has_min() ? s.min() : -INFINITY;
    const double hi = max                      ? *max
                      : !s.max_field().empty() ? spec::value_at(scene, s.max_field())
                      : s.has_max()            ? s.max()
                                               : INFINITY;
    if (lo == 0 && s.min_exclusive() && !spec::zero_is_default(s) && !s.max_exclusive() &&
        hi < INFINITY) {
      positive(path, v, hi);
    } else {
      in(path, v, lo, hi, s.min_exclusive(), s.max_exclusive());
    }
  }
  // msg.name checked against its spec, path prefix.name.
  void field(const pb::Message& msg, const std::string& prefix, const std::string& name,
             std::optional<double> max = {}) {
    const pb::FieldDescriptor& f = spec::field(*msg.GetDescriptor(), name);
    range(prefix + "." + name, spec::value(msg, f), *spec::of(f), max);
  }
  // every field of msg whose range always applies (no applies_when, no range_text).
  void fields(const pb::Message& msg, const std::string& prefix) {
    const pb::Descriptor& d = *msg.GetDescriptor();
    for (int i = 0; i < d.field_count(); ++i) {
      const pb::FieldDescriptor& f = *d.field(i);
      const v1::FieldSpec* s = spec::of(f);
      if (!s || f.is_repeated() || !s->applies_when().empty() || !s->range_text().empty()) continue;
      if (!s->has_min() && !s->has_max() && s->max_field().empty()) continue;
      range(prefix + "." + f.name(), spec::value(msg, f), *s);
    }
  }
};

void check_explicit(Checker& c, const v1::Scene& sc) {
  const auto& p = sc.particles();
  const auto& d = sc.domain();
  const pb::Descriptor& pd = *v1::ParticleInit::descriptor();
  const v1::FieldSpec& vspec = *spec::of(spec::field(pd, "vx_m_per_s"));
  for (int i = 0; i < p.explicit__size(); ++i) {
    const auto& e = p.explicit_(i);
    const std::string base = "particles.explicit[" + std::to_string(i) + "]";
    const double di = e.diameter_m() > 0 ? e.diameter_m() : p.diameter_m();
    c.field(e, base, "diameter_m");
    c.field(e, base, "x_m");
    c.field(e, base, "y_m");
    // spec range_text: [d/2, domain.liquid_height_m]
    if (d.liquid_height_m() > 0)
      c.in(base + ".z_m", e.z_m(), di / 2, d.liquid_height_m(), false, false);
    // the three components share one message
    for (double v : {e.vx_m_per_s(), e.vy_m_per_s(), e.vz_m_per_s()}) {
      if (!std::isfinite(v) || v < vspec.min() || v > vspec.max()) {
        c.add(base + ".v", "velocity components must be in [" + num(vspec.min()) + ", " +
                               num(vspec.max()) + "] m/s (got " + num(v) + ")");
        break;
      }
    }
  }
}

// the diameters are drawn by rejection from the truncated law (placement.cc): a window that
// holds almost none of it never yields a diameter (a NORMAL law with sigma > 0 truncated to
// [d, d] drew forever)
void check_truncation(Checker& c, const v1::Particles& p) {
  const bool normal = p.distribution() == v1::NORMAL,
             log_normal = p.distribution() == v1::LOG_NORMAL;
  const double d = p.diameter_m(), sigma = normal ? p.diameter_sigma_m() : p.diameter_sigma_ln();
  if (!(normal || log_normal) || !(sigma > 0) || !(d > 0)) return;
  const double lo = p.diameter_min_m() ? p.diameter_min_m() : d / 2;
  const double hi = p.diameter_max_m() ? p.diameter_max_m() : 2 * d;
  if (!(lo > 0 && lo <= d && hi >= d)) return;  // reported above
  const double a = normal ? (lo - d) / sigma : std::log(lo / d) / sigma;
  const double b = normal ? (hi - d) / sigma : std::log(hi / d) / sigma;
  const double mass = 0.5 * (std::erf(b / M_SQRT2) - std::erf(a / M_SQRT2));
  constexpr double kMinMass = 0.01;
  if (!(mass >= kMinMass))
    c.add("particles.diameter_min_m",
          "the truncation [" + num(lo) + ", " + num(hi) + "] m holds " + num(mass) +
              " of the size law; at least " + num(kMinMass) +
              " is needed to draw the diameters: widen [diameter_min_m, diameter_max_m] "
              "or lower the sigma (0 gives diameter_m alone)");
}

}  // namespace

std::vector<FieldError> check_scene_fields(const v1::Scene& sc) {
  std::vector<FieldError> out;
  Checker c{sc, out};
  if (const std::string why = utf8_problem(sc.name()); !why.empty())
    c.add("name", why);
  else if (utf8_length(sc.name()) > 200)
    c.add("name",
          "must be at most 200 characters (got " + std::to_string(utf8_length(sc.name())) + ")");

  const auto& d = sc.domain();
  c.fields(d, "domain");
  c.fields(sc.fluid(), "fluid");

  const auto& p = sc.particles();
  c.fields(p, "particles");
  if (p.distribution() == v1::NORMAL) c.field(p, "particles", "diameter_sigma_m");
  if (p.distribution() == v1::LOG_NORMAL) c.field(p, "particles", "diameter_sigma_ln");
  if (p.diameter_min_m() != 0 || p.diameter_max_m() != 0) {
    const double lo = p.diameter_min_m() ? p.diameter_min_m() : p.diameter_m() / 2;
    const double hi = p.diameter_max_m() ? p.diameter_max_m() : 2 * p.diameter_m();
    if (!(lo > 0 && lo <= p.diameter_m() && hi >= p.diameter_m()))
      c.add("particles.diameter_min_m",
            "must satisfy 0 < diameter_min_m <= diameter_m <= diameter_max_m (got " + num(lo) +
                ", " + num(p.diameter_m()) + ", " + num(hi) + ")");
  }
  check_truncation(c, p);
  // count 0 with a liquid height given is an explicit empty run (pure filter medium)
  if (p.explicit__size() == 0 && p.count() == 0 && p.solids_volume_fraction() == 0 &&
      d.liquid_height_m() == 0)
    c.add("particles.count",
          "must be > 0 (or set particles.solids_volume_fraction, or list particles.explicit, or "
          "give domain.liquid_height_m for a run without particles)");
  if (p.explicit__size() == 0 && d.liquid_height_m() == 0 &&
      !(p.solids_volume_fraction() > 0 && p.count() > 0))
    c.add("domain.liquid_height_m",
          "must be > 0 unless both particles.count and particles.solids_volume_fraction are set "
          "(got 0)");
  // the count a solids fraction or a list gives is bounded like particles.count: drawing
  // and placing more would exhaust memory before any limit is checked
  const double n_max = spec::of(spec::field(*v1::Particles::descriptor(), "count"))->max();
  if (p.explicit__size() > n_max)
    c.add("particles.explicit",
          "at most " + num(n_max) + " particles (got " + std::to_string(p.explicit__size()) + ")");
  else if (p.count() == 0 && estimate_particle_count(sc) > n_max)
    c.add("particles.solids_volume_fraction",
          "gives about " + num(estimate_particle_count(sc)) + " particles in the domain; at most " +
              num(n_max) + " (particles.count's maximum): lower it or the domain (got " +
              num(p.solids_volume_fraction()) + ")");
  check_explicit(c, sc);
  const double dmax =
      p.diameter_max_m() ? p.diameter_max_m() : p.diameter_m() * (p.distribution() > 1 ? 2 : 1);
  if (d.lx_m() > 0 && d.lx_m() < 3 * dmax)
    c.add("domain.lx_m",
          "must be >= 3 particle diameters (" + num(3 * dmax) + " m) (got " + num(d.lx_m()) + ")");
  if (d.ly_m() > 0 && d.ly_m() < 3 * dmax)
    c.add("domain.ly_m",
          "must be >= 3 particle diameters (" + num(3 * dmax) + " m) (got " + num(d.ly_m()) + ")");

  const auto& k = sc.contact();
  const bool force_eq = k.stiffness_model() == v1::FORCE_EQUILIBRIUM ||
                        (k.stiffness_model() == v1::STIFFNESS_MODEL_UNSPECIFIED && k.f_max_n() > 0);
  if (force_eq) {
    c.field(k, "contact", "f_max_n");
    c.field(k, "contact", "lambda0_rel");
  } else {
    c.field(k, "contact", "youngs_modulus_pa");
    c.field(k, "contact", "poisson_ratio");
  }
  c.fields(k, "contact");
  if (k.friction_dynamic() > k.friction_static())
    c.add("contact.friction_dynamic", "must be <= contact.friction_static (" +
                                          num(k.friction_static()) + ") (got " +
                                          num(k.friction_dynamic()) + ")");
  // force equilibrium puts the overlap at F_max at lambda_0: the failure threshold must
  // lie above it, or a run fails at its own design load
  if (force_eq) {
    const double lam = spec::or_default(k, "lambda0_rel");
    const double lim = spec::or_default(k, "max_overlap_rel");
    if (lam > 0 && lim > 0 && lam >= lim)
      c.add("contact.lambda0_rel", "must be < contact.max_overlap_rel (" + num(lim) +
                                       "), the overlap at which a run fails (got " + num(lam) +
                                       ")");
  }

  c.fields(sc.dlvo(), "dlvo");

  const auto& g = sc.magnetic();
  c.fields(g, "magnetic");
  if ((g.law() == v1::LANGEVIN || g.law() == v1::FROEHLICH_KENNELLY) && g.b_t() > 0 &&
      !(g.saturation_a_m2_per_kg() > 0))
    c.add("magnetic.saturation_a_m2_per_kg",
          "must be > 0 for a saturating magnetization law (got " + num(g.saturation_a_m2_per_kg()) +
              ")");
  if (g.b_t() > 0 && !(g.mass_susceptibility_m3_per_kg() > 0))
    c.add("magnetic.mass_susceptibility_m3_per_kg", "must be > 0 when magnetic.b_t > 0 (got 0)");

  const auto& pr = sc.process();
  c.fields(pr, "process");
  const bool flow = pr.mode() == v1::CONSTANT_PRESSURE || pr.mode() == v1::CONSTANT_RATE ||
                    (pr.mode() == v1::FLOW_MODE_UNSPECIFIED && pr.pressure_pa() > 0);
  if (flow) c.field(pr, "process", "medium_resistance_per_m");
  if (pr.mode() == v1::CONSTANT_PRESSURE && !(pr.pressure_pa() > 0))
    c.add("process.pressure_pa",
          "must be > 0 for CONSTANT_PRESSURE (got " + num(pr.pressure_pa()) + ")");
  if (pr.mode() == v1::CONSTANT_RATE) c.field(pr, "process", "filtrate_velocity_m_per_s");

  const auto& n = sc.numerics();
  c.fields(n, "numerics");

  const auto& s = sc.stop();
  c.fields(s, "stop");

  // the pore-flow analysis: its ranges apply when it is on
  const auto& pf = sc.analysis().pore_flow();
  if (pf.enabled())
    for (const char* name : {"voxels_per_diameter", "tolerance", "max_iterations", "max_voxels"})
      c.field(pf, "analysis.pore_flow", name);
  if (s.end_time_s() > 0 && n.sample_interval_s() > 0 &&
      s.end_time_s() / n.sample_interval_s() > 1e6)
    c.add("numerics.sample_interval_s", "must give at most 1e6 samples over stop.end_time_s (got " +
                                            num(s.end_time_s() / n.sample_interval_s()) + ")");

  const auto& o = sc.output();
  c.fields(o, "output");
  if (s.end_time_s() > 0 && o.snapshot_interval_s() > 0 &&
      s.end_time_s() / o.snapshot_interval_s() > kMaxSnapshots)
    c.add("output.snapshot_interval_s", "must give at most " + num(kMaxSnapshots) +
                                            " snapshots over stop.end_time_s (got " +
                                            num(s.end_time_s() / o.snapshot_interval_s()) + ")");
  return out;
}

Checked check_and_compile(const v1::Scene& sc, ThreadPool* pool) {
  Checked c;
  c.errors = check_scene_fields(sc);
  if (!c.errors.empty()) return c;
  // the physics checks: compile (time step stability, placement) reports the field
  try {
    c.model = compile(sc, pool);
  } catch (const CompileError& e) {
    c.errors.push_back(e.field);
  }
  return c;
}

std::vector<FieldError> validate_scene(const v1::Scene& sc) { return check_and_compile(sc).errors; }

std::string join_field_errors(const std::vector<FieldError>& errors) {
  std::string s;
  for (const auto& e : errors) s += (s.empty() ? "" : "; ") + e.to_string();
  return s;
}

}  // namespace magfilt
