#include "pipeline/cg_step.hpp"

#include "cg/symmetric_fill.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <filesystem>
#include <functional>
#include <sstream>

#include "core/decimal.hpp"
#include "core/error.hpp"
#include "io/json_file.hpp"

namespace greenpack {


void check_cg_width(const CgSettings& s, double box_length) {
  // the field is periodic: a kernel wider than a quarter of the box overlaps its own images
  // (exp(-(L/2)^2 / w^2) = 2 % at w = L/4) and smears the response over the whole box
  if (s.method != "none" && s.fft.width > 0.25 * box_length)
    throw Error("cg.width = " + shortest_decimal(s.fft.width) + " is above a quarter of the box length (L = " +
                shortest_decimal(box_length) + " d): the kernel would overlap its periodic images (allowed: cg.width <= L/4 = " +
                shortest_decimal(0.25 * box_length) + ")");
}

CgSettings cg_settings(const Config& cfg) {
  CgSettings s;
  s.method = cfg.cg.method;
  s.fft.width = cfg.cg.width;
  s.fft.spacing = cfg.cg.spacing;
  s.fft.spline_order = int(cfg.cg.spline_order);
  s.fft.line_points = int(cfg.cg.line_points);
  s.fft.threads = int(cfg.integration.threads);
  if (s.fft.spline_order % 2) throw Error("cg.spline_order must be even (got " + std::to_string(s.fft.spline_order) + ")");
  // a Gaussian narrower than the grid spacing falls between the nodes: sampled at spacing h, its
  // aliasing error is about exp(-pi^2 w^2 / h^2), 5e-5 at w = h and 8 % at w = h/2
  if (s.method != "none" && cfg.cg.width < cfg.cg.spacing)
    throw Error("cg.width = " + shortest_decimal(cfg.cg.width) + " is below cg.spacing = " + shortest_decimal(cfg.cg.spacing) +
                ": the kernel would fall between the grid nodes (allowed: cg.width >= cg.spacing; the paper's w is 1 d)");
  s.direct = {cfg.cg.width, cfg.cg.cutoff};
  const auto names = split_list(cfg.cg.components);
  if (names.empty()) throw Error("cg.components is empty (allowed: all, or some of xx yy zz xy yz xz)");
  if (names.size() == 1 && names[0] == "all") {
    s.components = all_components();
  } else {
    for (const auto& n : names) {
      const StressComponent c = parse_component(n, "cg.components");
      if (std::find(s.components.begin(), s.components.end(), c) != s.components.end())
        throw Error("cg.components names " + n + " twice");
      s.components.push_back(c);
    }
  }
  for (const auto& w : split_list(cfg.cg.save_field)) {
    if (w == "vti") s.vti = true;
    else if (w == "npy") s.npy = true;
    else if (w != "none") throw Error("cg.save_field: unknown format '" + w + "' (allowed: vti, npy, none)");
  }
  s.precision = parse_precision(cfg.cg.precision);
  const auto kept = split_list(cfg.output.field_components);
  if (kept.size() == 1 && kept[0] == "all") {
    s.saved = s.components;
  } else {
    if (kept.empty()) throw Error("output.field_components is empty (allowed: all, or some of cg.components)");
    for (const auto& n : kept) {
      const StressComponent c = parse_component(n, "output.field_components");
      if (std::find(s.components.begin(), s.components.end(), c) == s.components.end())
        throw Error("output.field_components names " + n + ", which cg.components = \"" + cfg.cg.components +
                    "\" does not compute");
      if (std::find(s.saved.begin(), s.saved.end(), c) != s.saved.end())
        throw Error("output.field_components names " + n + " twice");
      s.saved.push_back(c);
    }
  }
  return s;
}

std::vector<StressComponent> deposited_components(const CgSettings& s, const WedgeGeometry* symmetry) {
  return symmetry && s.method == "fft" ? component_closure(s.components, symmetry->group.kind) : s.components;
}

namespace {

// The FFT field of the asked components from INPUT (the states' lists, or their branches). On a
// wedge the components the group mixes them with are deposited too (the wedge's fill needs them:
// 3 components from 1/48 of the branches beat 1 from all), then dropped.
template <class Input>
StressField fft_field(Input&& input, const Box& box, const CgSettings& s, const WedgeGeometry* symmetry, FftTimings* tm) {
  FftParams fp = s.fft;
  fp.symmetry = symmetry;
  const std::vector<StressComponent> comps = deposited_components(s, symmetry);
  StressField f = fft_stress(std::forward<Input>(input), box, comps, fp, tm);
  if (comps == s.components) return f;
  StressField asked;
  asked.grid = f.grid;
  asked.width = f.width;
  asked.components = s.components;
  asked.layout = f.layout;
  for (StressComponent c : s.components)
    asked.data.push_back(std::move(f.data[std::size_t(std::find(comps.begin(), comps.end(), c) - comps.begin())]));
  return asked;
}

// The largest force of what made a field, and the contact that carries it ("" when unknown), for
// the message of a field that overflowed.
struct LargestForce {
  double force = 0;
  std::string contact;
};

// A field that overflowed (its own arithmetic, or float32 on the way to the file) is never
// written: the contacts that made it are named instead, by their largest force.
void check_field_finite(const StressField& f, FieldPrecision precision, const std::function<LargestForce()>& largest) {
  const double limit = precision == FieldPrecision::float32 ? 3.4e38 : std::numeric_limits<double>::max();
  std::size_t bad_c = f.components.size();
  for (std::size_t k = 0; k < f.components.size() && bad_c == f.components.size(); ++k)
    for (double v : f.data[k])
      if (!(std::fabs(v) <= limit)) {
        bad_c = k;
        break;
      }
  if (bad_c == f.components.size()) return;
  const LargestForce worst = largest();
  char b[128];
  std::snprintf(b, sizeof b, "%.3g", worst.force);
  throw Error(std::string("the coarse-grained field overflows (") + component_name(f.components[bad_c]) + " is not finite" +
              (precision == FieldPrecision::float32 ? " in float32, cg.precision" : "") + "): the contacts' forces are too large " +
              "for it; the largest is " + b + " k d" + (worst.contact.empty() ? std::string() : " (" + worst.contact + ")") +
              ", where the packing's forces are of order kn times an overlap");
}

// The field's files written to DIR/STEM.* and its record (FIELD: the field, T0 and T1 the times
// before and after it was made, TM the FFT's timings).
nlohmann::json field_record(StressField&& f, const FftTimings& tm, double t0, double t1, const CgSettings& s,
                            const std::string& dir, const std::string& stem, bool response, StressField* out);

}  // namespace

nlohmann::json coarse_grain_step(std::vector<DepositBranch> branches, const Box& box, const CgSettings& s, const std::string& dir,
                                 const std::string& stem, StressField* out, const WedgeGeometry* symmetry) {
  if (s.method != "fft") throw Error("the field of branches is the FFT method's (internal error)");
  const double t0 = omp_get_wtime();
  LargestForce worst;  // the branch of the largest force, named by the contact its rank encodes
  std::uint64_t worst_rank = 0;
  for (const auto& b : branches)
    if (norm(b.force) >= worst.force) worst.force = norm(b.force), worst_rank = b.rank;
  if (!branches.empty())
    worst.contact = "particles " + std::to_string(rank_id_i(worst_rank)) + " and " + std::to_string(rank_id_j(worst_rank));
  FftTimings tm;
  StressField f = fft_field(std::move(branches), box, s, symmetry, &tm);
  const double t1 = omp_get_wtime();
  check_field_finite(f, s.precision, [&] { return worst; });
  return field_record(std::move(f), tm, t0, t1, s, dir, stem, true, out);
}

nlohmann::json coarse_grain_step(const std::vector<SignedContacts>& states, const Box& box, const CgSettings& s,
                                 const std::string& dir, const std::string& stem, StressField* out,
                                 const WedgeGeometry* symmetry) {
  if (s.method == "none") return nullptr;
  const double t0 = omp_get_wtime();
  StressField f;
  FftTimings tm;
  if (s.method == "fft") {
    f = fft_field(states, box, s, symmetry, &tm);
  } else {
    std::vector<std::pair<const std::vector<ContactRecord>*, double>> st;
    for (const auto& x : states) st.push_back({x.contacts, x.sign});
    f = direct_field(st, box, s.components, s.direct, s.fft.spacing, s.fft.threads);
  }
  const double t1 = omp_get_wtime();
  check_field_finite(f, s.precision, [&] {
    LargestForce worst;
    for (const auto& st : states)
      for (const auto& c : *st.contacts)
        if (norm(c.force) >= worst.force)
          worst = {norm(c.force), "particles " + std::to_string(c.id_i) + " and " + std::to_string(c.id_j)};
    return worst;
  });
  bool response = false;  // a signed pair of states: sigma_f - sigma_i
  for (const auto& x : states) response = response || x.sign < 0;
  return field_record(std::move(f), tm, t0, t1, s, dir, stem, response, out);
}

namespace {

nlohmann::json field_record(StressField&& f, const FftTimings& tm, double t0, double t1, const CgSettings& s,
                            const std::string& dir, const std::string& stem, bool response, StressField* out) {
  nlohmann::json files = nlohmann::json::array();
  namespace fs = std::filesystem;
  const std::string what = response ? "sigma_f - sigma_i (stress response)" : "sigma (stress)";
  // the files keep s.saved, in that order (read from the field: no copy of its arrays)
  const std::vector<StressComponent>& saved = s.saved.empty() ? f.components : s.saved;
  if (s.vti) {
    write_field_vti((fs::path(dir) / (stem + ".vti")).string(), f, s.precision, what, saved);
    files.push_back(stem + ".vti");
  }
  if (s.npy) {
    write_field_npy((fs::path(dir) / (stem + ".npy")).string(), f, s.precision, saved);
    write_json_file((fs::path(dir) / (stem + ".npy.json")).string(), field_file_metadata(f, s.precision, what, saved));
    files.push_back(stem + ".npy");
    files.push_back(stem + ".npy.json");
  }
  nlohmann::json comps = nlohmann::json::array(), computed = nlohmann::json::array(), stats = nlohmann::json::object();
  for (StressComponent c : f.components) {
    const FieldStats st = field_stats(f.view(c));
    const std::string name = component_name(c);
    computed.push_back(name);
    stats[name] = {{"min", st.min}, {"max", st.max}, {"mean", st.mean}};
  }
  for (StressComponent c : saved) comps.push_back(component_name(c));
  nlohmann::json j = {{"method", s.method},
                      {"width", f.width},
                      {"grid", {{"points_per_side", f.grid.n}, {"spacing", f.grid.spacing()}, {"origin", {0, 0, 0}},
                                {"box_length", f.grid.length}}},
                      {"components", comps},  // what the field files hold, in their order
                      {"computed_components", computed},
                      {"layout", "numpy shape (n, n, n, components), Fortran order: a[ix, iy, iz, c] at (ix, iy, iz) * spacing"},
                      // how the run held it in memory (the files always hold the whole grid)
                      {"stored", f.layout.octant ? "octant" : "whole grid"},
                      {"precision", s.precision == FieldPrecision::float32 ? "float32" : "float64"},
                      {"files", files},
                      {"stats", stats},
                      {"timings", {{"field_s", t1 - t0}, {"write_s", omp_get_wtime() - t1}}}};
  if (s.method == "fft") {
    j["spline_order"] = s.fft.spline_order;
    j["line_points"] = tm.line_points;
    j["timings"]["deposit_s"] = tm.deposit;
    j["timings"]["transform_s"] = tm.transform;
    j["deposited_branches"] = tm.deposited;
    j["filled_from_wedge"] = tm.symmetric_fill;
  } else {
    j["cutoff"] = s.direct.cutoff;
  }
  if (out) *out = std::move(f);
  return j;
}

}  // namespace

}  // namespace greenpack
