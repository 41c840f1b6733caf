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
  const json& settings = p.analysis().detail.contains("settings") ? p.analysis().detail["settings"] : json();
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

std::string legend_across_top(const std::vector<LegendEntry>& entries, int width_px, int height_px, double font_px, double* below) {
  // an entry's width from its visible characters (markup left out, a UTF-8 character counted once)
  auto chars = [](const std::string& t) {
    std::size_t n = 0;
    for (char ch : t) {
      const unsigned char c = static_cast<unsigned char>(ch);
      n += !(c == '{' || c == '}' || c == '_' || c == '^' || (c & 0xc0) == 0x80);
    }
    return double(n);
  };
  const double em = font_px, sample = 2.0 * em, gap = 0.4 * em, spacing = 1.4 * em, usable = 0.96 * width_px;
  std::vector<std::vector<std::size_t>> rows(1);
  std::vector<double> row_width(1, 0.0);
  auto width_of = [&](std::size_t k) { return sample + gap + 0.5 * em * chars(entries[k].text); };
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

std::string friction_colour(double mu, const std::vector<double>& frictions) {
  if (!(mu > 0)) return " lc rgb '#000000'";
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
  std::snprintf(b, sizeof b, " lc rgb '#%02x%02x%02x'", channel(16), channel(8), channel(0));
  return b;
}

}  // namespace greenpack::report_detail
