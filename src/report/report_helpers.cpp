// The helpers the report's figures share (declared in report_figures.hpp): number and file-name text,
// the colour range, the checks of a point's run.json and the settings and configuration it recorded, log-axis tics.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <set>

#include "io/contacts_file.hpp"
#include "report/report_figures.hpp"

namespace greenpack::report_detail {

std::string file_safe(const std::string& s) {
  std::string o;
  for (char c : s) o += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
  return o;
}

std::string symmetric_cbrange(double a) {
  if (!(a > 0) || !std::isfinite(a)) a = 1;
  char b[96];
  std::snprintf(b, sizeof b, "set cbrange [%.6g:%.6g]\n", -a, a);
  return b;
}

std::map<std::int64_t, Vec3> positions(const std::string& path, Box* box) {
  std::map<std::int64_t, Vec3> m;
  for (const auto& c : read_contacts(path, box)) {
    m.emplace(c.id_i, c.xi);
    m.emplace(c.id_j, c.xj);
  }
  return m;
}

double setting(const Point& p, const char* k) {
  // the settings the analysis recorded, then those of the last greenpack analyze, then the run's configuration
  const json& settings = p.run.analysis && p.analysis().detail.contains("settings") ? p.analysis().detail["settings"] : json();
  const json& analysis = p.run.config.contains("analysis") ? p.run.config["analysis"] : json();
  for (const json* o : {&settings, &p.run.analysis_config, &analysis})
    if (o->is_object() && o->contains(k) && (*o)[k].is_number()) return (*o)[k].get<double>();
  return std::nan("");
}

std::string box_limit_text(const std::vector<Point>& points) {
  std::set<std::string> v;
  for (const auto& p : points)
    if (std::isfinite(setting(p, "box_limited_fraction"))) v.insert(fmt(setting(p, "box_limited_fraction")));
  return v.size() == 1 ? *v.begin() + " of the scan limit" : "the recorded fraction of the scan limit";
}

std::string config_text(const Point& p, const char* sect, const char* k) {
  const json& c = p.run.config;
  if (!c.contains(sect) || !c[sect].is_object() || !c[sect].contains(k)) return "";
  const json& v = c[sect][k];
  return v.is_string() ? v.get<std::string>() : v.is_number() ? fmt(v.get<double>(), 6) : v.dump();
}

std::string fit_labels(const std::vector<std::pair<std::string, std::string>>& fits) {
  std::string s;
  for (std::size_t i = 0; i < fits.size(); ++i)
    s += "set label " + std::to_string(10 + i) + " " + gq(fits[i].first) + " at graph 0.97, graph " + fmt(0.93 - 0.1 * double(i), 3) +
         " right front tc rgb '" + fits[i].second + "'\n";
  return s;
}

double visible_chars(const std::string& text) {
  std::size_t n = 0;
  for (char ch : text) {
    const unsigned char c = static_cast<unsigned char>(ch);
    n += !(c == '{' || c == '}' || c == '_' || c == '^' || (c & 0xc0) == 0x80);
  }
  return double(n);
}

std::vector<double> spread_apart(const std::vector<double>& y, double gap, double lo, double hi) {
  const std::size_t n = y.size();
  if (!n) return {};
  // pool adjacent violators on z_i = y_i - i gap: blocks of equal z, each at its members' mean
  std::vector<double> mean, count;
  for (std::size_t i = 0; i < n; ++i) {
    mean.push_back(y[i] - double(i) * gap), count.push_back(1);
    while (mean.size() > 1 && mean[mean.size() - 2] > mean.back()) {
      const double c = count[count.size() - 2] + count.back();
      const double m = (mean[mean.size() - 2] * count[count.size() - 2] + mean.back() * count.back()) / c;
      mean.pop_back(), count.pop_back();
      mean.back() = m, count.back() = c;
    }
  }
  // the bounds on z (the lowest label at LO or above, the highest at HI or below); a stack taller
  // than the room is centred on it
  const double zlo = lo, zhi = hi - double(n - 1) * gap;
  std::vector<double> p;
  for (std::size_t b = 0; b < mean.size(); ++b)
    for (int k = 0; k < int(count[b]); ++k) {
      const double z = zlo <= zhi ? std::clamp(mean[b], zlo, zhi) : 0.5 * (zlo + zhi);
      p.push_back(z + double(p.size()) * gap);
    }
  return p;
}

namespace {

// a labelled curve's end: its last finite point, and the heights of its finite points from there
// backwards, in graph units (0 .. 1 up the frame)
struct CurveEnd {
  std::size_t k;             // the curve's index
  double x, y;               // the last finite point, in the plot's units
  std::vector<double> back;  // the heights, the last first
};

std::vector<CurveEnd> curve_ends(const std::vector<CurveLabel>& curves, double ylo, double yhi) {
  std::vector<CurveEnd> ends;
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const CurveLabel& c = curves[k];
    CurveEnd e{k, NAN, NAN, {}};
    for (std::size_t i = std::min(c.x.size(), c.y.size()); i-- > 0;)
      if (std::isfinite(c.x[i]) && std::isfinite(c.y[i])) {
        if (e.back.empty()) e.x = c.x[i], e.y = c.y[i];
        e.back.push_back(yhi > ylo ? (c.y[i] - ylo) / (yhi - ylo) : 0.5);
      }
    if (!e.back.empty()) ends.push_back(std::move(e));
  }
  return ends;
}

using EndIt = std::vector<CurveEnd>::iterator;

// Curves that never come apart [FIRST, LAST) in the given order, or its reverse where that continues
// the sequence from the label next to them (below, else above; ALL: every end, bottom to top), so
// that a run of frictions that slide alike still reads 0.02, 0.05, 0.1 beside its neighbour 0.01.
void order_together(EndIt first, EndIt last, EndIt begin, EndIt end) {
  std::stable_sort(first, last, [](const CurveEnd& u, const CurveEnd& v) { return u.k < v.k; });
  auto dist = [](EndIt e, std::size_t k) { return e->k > k ? e->k - k : k - e->k; };
  if (first != begin ? dist(last - 1, (first - 1)->k) < dist(first, (first - 1)->k)
                     : last != end && dist(first, last->k) < dist(last - 1, last->k))
    std::reverse(first, last);
}

// A crowd of ends (each within half a line, GAP / 2, of the next) in the order of its curves where
// they come apart, stepping back from the end from the J-th point on; those still together there the
// same way from the next point on (order_together where they never come apart).
void order_crowd(EndIt first, EndIt last, std::size_t j, double gap, EndIt begin, EndIt end) {
  if (last - first < 2) return;
  for (;; ++j) {
    double lo = 1e300, hi = -1e300;
    for (auto e = first; e != last; ++e) {
      if (j >= e->back.size()) return order_together(first, last, begin, end);  // one of them has no point there
      lo = std::min(lo, e->back[j]), hi = std::max(hi, e->back[j]);
    }
    if (hi - lo >= gap) break;
  }
  std::stable_sort(first, last, [j](const CurveEnd& u, const CurveEnd& v) { return u.back[j] < v.back[j]; });
  for (auto a = first, b = first; a != last; a = b) {
    for (b = a + 1; b != last && b->back[j] - (b - 1)->back[j] < 0.5 * gap;) ++b;
    order_crowd(a, b, j + 1, gap, begin, end);
  }
}

// The labels' order, bottom to top: that of the curves' ends; but a crowd of ends (curves that
// converge, as profiles do far from the source) in the order of its curves where they come apart,
// else its order would be that of the noise and its labels would not read in sequence.
void order_ends(std::vector<CurveEnd>& ends, double gap) {
  std::stable_sort(ends.begin(), ends.end(), [](const CurveEnd& a, const CurveEnd& b) { return a.back[0] < b.back[0]; });
  for (auto a = ends.begin(), b = a; a != ends.end(); a = b) {
    for (b = a + 1; b != ends.end() && b->back[0] - (b - 1)->back[0] < 0.5 * gap;) ++b;
    order_crowd(a, b, 1, gap, ends.begin(), ends.end());
  }
}

}  // namespace

std::string curve_labels(const std::vector<CurveLabel>& curves, const LabelFrame& frame) {
  const double W = frame.width, H = frame.height, em = frame.font_px, label_px = em * curve_label_pt / 9;
  // the frame: room below for the x tics and label, above for the top tic's half (and a legend), and
  // on the right for the leader and the longest label
  double longest = 0;
  for (const auto& c : curves) longest = std::max(longest, visible_chars(c.text));
  const double right = 1 - (1.2 * em + 0.55 * label_px * longest + 0.4 * em) / W;
  const double bottom = 3.4 * em / H, top = 1 - (frame.top_px + 0.8 * em) / H;
  std::string s = "set tmargin at screen " + fmt(top, 6) + "\nset bmargin at screen " + fmt(bottom, 6) + "\nset rmargin at screen " + fmt(right, 6) +
                  "\nset yrange [" + fmt(frame.ylo, 9) + ":" + fmt(frame.yhi, 9) + "]\n";
  // a line of the labels' text apart, in graph units of the frame's height
  const double gap = 1.15 * label_px / ((top - bottom) * H);
  std::vector<CurveEnd> ends = curve_ends(curves, frame.ylo, frame.yhi);
  std::vector<double> want;  // the ends' heights, ascending (a crowd's members, reordered, share its places)
  for (const CurveEnd& e : ends) want.push_back(e.back[0]);
  std::sort(want.begin(), want.end());
  order_ends(ends, gap);
  const std::vector<double> at = spread_apart(want, gap, 0, 1);
  const std::string lead_to = fmt(right + 1.0 * em / W, 6), text_at = fmt(right + 1.2 * em / W, 6);
  for (std::size_t i = 0; i < ends.size(); ++i) {
    const CurveLabel& c = curves[ends[i].k];
    const std::string tag = std::to_string(curve_label_tag + int(i)), ys = fmt(at[i], 6);
    s += "set arrow " + tag + " from first " + fmt(ends[i].x, 9) + ", first " + fmt(ends[i].y, 9) + " to screen " + lead_to + ", graph " + ys +
         " nohead lw 1 dt 3 lc rgb '" + c.rgb + "' front\n"
         "set label " + tag + " " + gq(c.text) + " at screen " + text_at + ", graph " + ys + " left font '," + fmt(curve_label_pt) +
         "' tc rgb '" + c.rgb + "' front\n";
  }
  return s;
}

std::string legend_across_top(const std::vector<LegendEntry>& entries, int width_px, int height_px, double font_px, double* below) {
  const double em = font_px, sample = 2.0 * em, gap = 0.4 * em, spacing = 1.4 * em, usable = 0.96 * width_px;
  std::vector<std::vector<std::size_t>> rows(1);
  std::vector<double> row_width(1, 0.0);
  auto width_of = [&](std::size_t k) { return sample + gap + 0.5 * em * visible_chars(entries[k].text); };
  for (std::size_t k = 0; k < entries.size(); ++k) {
    if (!rows.back().empty() && row_width.back() + spacing + width_of(k) > usable) {
      rows.emplace_back();
      row_width.push_back(0.0);
    }
    row_width.back() += (rows.back().empty() ? 0 : spacing) + width_of(k);
    rows.back().push_back(k);
  }
  std::string s;
  int tag = 100, arrow = 100;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const double y = 1 - (0.35 + 1.25 * double(r) + 0.5) * em / height_px;
    double x = 0.5 * (width_px - row_width[r]);
    for (std::size_t k : rows[r]) {
      const LegendEntry& e = entries[k];
      const std::string ys = fmt(y, 6);
      if (e.line)
        s += "set arrow " + std::to_string(arrow++) + " from screen " + fmt((x + 0.1 * em) / width_px, 6) + ", screen " + ys + " to screen " +
             fmt((x + sample - 0.1 * em) / width_px, 6) + ", screen " + ys + " nohead " + e.sample + " front\n";
      else
        s += "set label " + std::to_string(tag++) + " '' at screen " + fmt((x + 0.5 * sample) / width_px, 6) + ", screen " + ys + " point " +
             e.sample + " front\n";
      s += "set label " + std::to_string(tag++) + " " + gq(e.text) + " at screen " + fmt((x + sample + gap) / width_px, 6) + ", screen " + ys +
           " left front\n";
      x += width_of(k) + spacing;
    }
  }
  if (below) *below = (0.35 + 1.25 * double(rows.size()) + 0.3) * em;
  return s;
}

double tic_step(double span, double max_intervals) {
  if (!(span > 0)) return 1;
  const double want = span / std::max(1.0, std::floor(max_intervals));
  const double decade = std::pow(10.0, std::floor(std::log10(want)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * decade >= want * (1 - 1e-9)) return m * decade;
  return 10 * decade;
}

DecadeScale decade_scale(double max_abs) {
  if (!std::isfinite(max_abs) || max_abs <= 0) return {};
  const int k = int(std::floor(std::log10(max_abs)));
  if (k >= -1 && k <= 2) return {};
  return {std::pow(10.0, k), "10^{" + std::to_string(k) + "} "};
}

std::string profile_bin_text(const Point& p) {
  const std::string b = config_text(p, "analysis", "profile_bin"), g = config_text(p, "cg", "spacing");
  if (b.empty()) return "";
  return " Radial bins of " + (b == "0" ? (g.empty() ? std::string("the grid spacing") : g + " d (the grid spacing cg.spacing)") : b + " d") +
         " (analysis.profile_bin).";
}

std::string log_tics(double lo, double hi) {
  std::string out;
  if (!(lo > 0) || !(hi > lo)) return "1";
  const std::vector<double> steps = hi / lo < 4     ? std::vector<double>{1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8}
                                    : hi / lo < 100 ? std::vector<double>{1, 2, 5}
                                                    : std::vector<double>{1};
  for (int k = int(std::floor(std::log10(lo))); k <= int(std::ceil(std::log10(hi))); ++k)
    for (double m : steps) {
      const double v = m * std::pow(10.0, k);
      if (v < lo * (1 - 1e-9) || v > hi * (1 + 1e-9)) continue;
      out += std::string(out.empty() ? "" : ", ") + "'" + fmt(v, 6) + "' " + fmt(v, 12);
    }
  return out.empty() ? "'" + fmt(lo) + "' " + fmt(lo, 12) + ", '" + fmt(hi) + "' " + fmt(hi, 12) : out;
}

std::string friction_rgb(double mu, const std::vector<double>& frictions) {
  if (!(mu > 0)) return "#000000";
  // the position on the map: half by log mu over the series' range, half by the friction's rank
  // among them, so that the colours keep the order and the spacing of log mu and no two are closer
  // than half a rank step (frictions crowded in one decade would otherwise share a colour)
  std::vector<double> m;
  for (double v : frictions)
    if (v > 0) m.push_back(v);
  std::sort(m.begin(), m.end());
  m.erase(std::unique(m.begin(), m.end()), m.end());
  double t = 0;
  if (m.size() > 1) {
    const double lo = m.front(), hi = m.back();
    const double by_log = std::clamp(std::log(mu / lo) / std::log(hi / lo), 0.0, 1.0);
    const double by_rank = double(std::lower_bound(m.begin(), m.end(), mu) - m.begin()) / double(m.size() - 1);
    t = 0.5 * by_log + 0.5 * std::clamp(by_rank, 0.0, 1.0);
  }
  // viridis (its ten stops), from the dark end to 0.85 of the way (the yellow end is too light for lines)
  const unsigned* stops = viridis_stops;
  const double u = 0.85 * t * 9;
  const int a = std::min(int(u), 8);
  const double f = u - a;
  auto channel = [&](int shift) {
    const double c0 = (stops[a] >> shift) & 0xff, c1 = (stops[a + 1] >> shift) & 0xff;
    return int(std::lround(c0 + f * (c1 - c0)));
  };
  char b[32];
  std::snprintf(b, sizeof b, "#%02x%02x%02x", channel(16), channel(8), channel(0));
  return b;
}

}  // namespace greenpack::report_detail
