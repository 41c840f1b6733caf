// The LAMMPS input deck of one point's relaxation and the reader of its log (io/lammps.hpp);
// the data and dump files are in lammps.cpp.
#include "io/lammps.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <cmath>
#include <cstdint>
#include <vector>
#include <sstream>
#include <unordered_map>

#include "core/error.hpp"
#include "dem/contact_law.hpp"
#include "io/atomic_file.hpp"

namespace greenpack {

std::string lammps_contact_dumps(const std::string& atoms_dump, const std::string& contacts_dump, long every) {
  const std::string n = std::to_string(every);
  return "compute gp_force all pair/local fx fy fz p1 p2 p3 cutoff radius\n"
         "compute gp_ids all property/local patom1 patom2 cutoff radius\n"
         "dump gp_atoms all custom " + n + " " + atoms_dump + " id x y z radius\n"
         "dump gp_contacts all local " + n + " " + contacts_dump +
         " c_gp_ids[1] c_gp_ids[2] c_gp_force[1] c_gp_force[2] c_gp_force[3] c_gp_force[4] c_gp_force[5] c_gp_force[6]\n"
         "dump_modify gp_atoms format float %.17g\n"
         "dump_modify gp_contacts format float %.17g\n";
}

std::string lammps_point_deck(const LammpsPointDeck& d) {
  std::string o;
  char buf[1024];
  auto put = [&](const char* fmt, auto... a) {
    std::snprintf(buf, sizeof buf, fmt, a...);
    o += buf;
  };
  {
    std::istringstream c(d.comment);
    for (std::string line; std::getline(c, line);) o.append("# ").append(line).append("\n");
  }
  const ContactParams& c = d.contact;
  o += "units lj\natom_style sphere\natom_modify map array\nboundary p p p\ncomm_modify vel yes\n";
  o.append("read_data ").append(d.data_file).append("\n");
  put("pair_style %s %.17g %.17g %.17g %.17g %.17g 1\npair_coeff * *\n", lammps_pair_style(c), c.kn, c.kt, c.gamman, c.gammat, c.friction);
  put("neighbor %.17g bin\nneigh_modify delay 0 every 1 check yes\ntimestep %.17g\nfix gp_nve all nve/sphere\n", d.skin, c.dt);
  o += "# the residual: the largest |F| and |T|/R\n"
       "variable gp_fa atom sqrt(fx*fx+fy*fy+fz*fz)\n"
       "compute gp_tq all property/atom tqx tqy tqz radius\n"
       "variable gp_ta atom sqrt(c_gp_tq[1]*c_gp_tq[1]+c_gp_tq[2]*c_gp_tq[2]+c_gp_tq[3]*c_gp_tq[3])/c_gp_tq[4]\n"
       "compute gp_fm all reduce max v_gp_fa\ncompute gp_tm all reduce max v_gp_ta\n"
       "variable gp_res equal (c_gp_fm>=c_gp_tm)*c_gp_fm+(c_gp_fm<c_gp_tm)*c_gp_tm\n"
       "thermo_style custom step v_gp_res\nthermo_modify format float %.17g\n";
  o += "# the contacts, for the dumps (force on patom1 from patom2: normal part, then tangential)\n"
       "compute gp_force all pair/local fx fy fz p1 p2 p3 cutoff radius\n"
       "compute gp_ids all property/local patom1 patom2 cutoff radius\n";
  auto dumps = [&](const std::string& atoms, const std::string& contacts) {
    o.append("dump gp_a all custom 1 ").append(atoms).append(" id x y z vx vy vz omegax omegay omegaz fx fy fz tqx tqy tqz radius\n");
    o.append("dump_modify gp_a sort id format float %.17g\n");
    o.append("dump gp_c all local 1 ").append(contacts);
    o.append(" c_gp_ids[1] c_gp_ids[2] c_gp_force[1] c_gp_force[2] c_gp_force[3] c_gp_force[4] c_gp_force[5] c_gp_force[6]\n");
    o.append("dump_modify gp_c format float %.17g\nrun 0\nundump gp_a\nundump gp_c\n");
  };
  // a relaxation from step 0: F0 at the start, fix halt every `every` steps on residual - threshold <= 0
  auto relaxation = [&](const char* stage, bool relative, double tol, long long max, int every) {
    put("# stage %s\nreset_timestep 0\nthermo %d\nrun 0\nvariable gp_%s_f0 equal $(v_gp_res:%%.17g)\n", stage, every, stage);
    if (relative) put("variable gp_%s_thr equal %.17g*v_gp_%s_f0\n", stage, tol, stage);
    else put("variable gp_%s_thr equal %.17g\n", stage, tol);
    put("variable gp_%s_left equal v_gp_res-v_gp_%s_thr\n", stage, stage);
    put("if \"${gp_%s_f0} > ${gp_%s_thr}\" then &\n  \"fix gp_halt all halt %d v_gp_%s_left <= 0 error continue\" &\n  \"run %lld\" \"unfix gp_halt\"\n",
        stage, stage, every, stage, max);
    put("print \"GREENPACK %s steps $(step) F0 $(v_gp_%s_f0:%%.17g) residual $(v_gp_res:%%.17g) threshold $(v_gp_%s_thr:%%.17g)\"\n", stage,
        stage, stage);
  };
  o += "# 1. the unperturbed packing: relaxed (a lattice already is), brought to rest, dumped\n";
  relaxation("initial", false, d.initial_threshold, d.initial_max_steps, d.initial_check_every);
  o += "velocity all set 0 0 0\nset group all omega 0 0 0\n";
  dumps(d.initial_atoms, d.initial_contacts);
  o += "# 2. the source swells: d -> d (1 + s), density kept\n";
  // one group per new diameter, ids 500 to a line
  std::vector<std::pair<double, std::vector<long long>>> by_d;
  for (const auto& [id, dia] : d.swollen) {
    auto it = std::find_if(by_d.begin(), by_d.end(), [&](const auto& g) { return g.first == dia; });
    if (it == by_d.end()) by_d.push_back({dia, {}}), it = by_d.end() - 1;
    it->second.push_back(id);
  }
  for (std::size_t g = 0; g < by_d.size(); ++g) {
    const auto& ids = by_d[g].second;
    for (std::size_t k = 0; k < ids.size(); k += 500) {
      o.append("group gp_src").append(std::to_string(g)).append(" id");
      for (std::size_t m = k; m < std::min(ids.size(), k + 500); ++m) o += " " + std::to_string(ids[m]);
      o += "\n";
    }
    put("set group gp_src%zu diameter %.17g\nset group gp_src%zu density %.17g\n", g, by_d[g].first, g, d.density);
  }
  o += "# 3. damped relaxation to the paper's criterion, then the final state dumped\n";
  relaxation("relax", true, d.tolerance, d.max_steps, d.check_every);
  dumps(d.final_atoms, d.final_contacts);
  o += "print \"GREENPACK done\"\n";
  return o;
}

LammpsPointLog read_lammps_point_log(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("cannot read the LAMMPS log " + path);
  LammpsPointLog out;
  std::string line;
  bool table = false, first = true;
  std::vector<std::pair<long long, double>> rows;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (first && line.rfind("LAMMPS (", 0) == 0) out.version = line.substr(8, line.find(')') == std::string::npos ? std::string::npos : line.find(')') - 8);
    first = false;
    if (out.error.empty() && line.rfind("ERROR", 0) == 0) out.error = line;
    std::istringstream w(line);
    std::string a, b, extra;
    w >> a >> b;
    if (a == "Step" && b == "v_gp_res") { table = true; continue; }
    if (a == "Loop" && b == "time") { table = false; continue; }
    if (table) {
      char* e1 = nullptr; char* e2 = nullptr;
      const double s = std::strtod(a.c_str(), &e1), r = std::strtod(b.c_str(), &e2);
      if (!a.empty() && !b.empty() && *e1 == 0 && *e2 == 0 && !(w >> extra)) {
        // a `run 0` after `reset_timestep 0` repeats step 0: the later value is the stage's start
        if (!rows.empty() && rows.back().first == (long long)s) rows.back().second = r;
        else rows.emplace_back((long long)s, r);
      }  // other lines in a table (fix halt's warning) are passed over
      continue;
    }
    if (a == "GREENPACK" && (b == "initial" || b == "relax")) {
      LammpsStageRecord& st = b == "initial" ? out.initial : out.relax;
      std::string k;
      double v;
      while (w >> k >> v) {
        if (k == "steps") st.steps = (long long)v;
        else if (k == "F0") st.initial_residual = v;
        else if (k == "residual") st.residual = v;
        else if (k == "threshold") st.threshold = v;
      }
      st.found = true;
      st.history = rows;
      rows.clear();
    } else if (a == "GREENPACK" && b == "done") {
      rows.clear();
    }
  }
  return out;
}

}  // namespace greenpack
