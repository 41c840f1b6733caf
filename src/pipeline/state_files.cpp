// The state files of a run directory (pipeline/state_files.hpp).
#include "pipeline/state_files.hpp"

#include "core/error.hpp"
#include "io/contacts_file.hpp"
#include "io/csv.hpp"
#include "io/vtk.hpp"

namespace greenpack {

namespace {

// Each particle's displacement from the initial state (minimum image), in the state's order, and their mean length.
std::vector<Vec3> displacements(const StateSnapshot& state, const StateSnapshot& initial, const Box& box, double* mean_length) {
  const Particles& p = state.particles;
  const std::size_t n = p.size();
  std::vector<std::size_t> initial_index(n);
  for (std::size_t i = 0; i < n; ++i) initial_index[std::size_t(initial.particles.id[i])] = i;
  std::vector<Vec3> u(n);
  double mean = 0;
  for (std::size_t i = 0; i < n; ++i) {
    u[i] = box.min_image(p.position[i], initial.particles.position[initial_index[std::size_t(p.id[i])]]);
    mean += norm(u[i]);
  }
  *mean_length = n ? mean / double(n) : 0.0;
  return u;
}

// The paper's Fig. 2 without the particle files: the particles within 0.5 d of the xz plane
// through c0, their offsets from c0 and displacements (a few thousand rows at N = 256 000).
void write_displacement_slab(const std::string& path, const StateSnapshot& state, const StateSnapshot& initial,
                             const Box& box, Vec3 c0) {
  double mean = 0;
  const std::vector<Vec3> u = displacements(state, initial, box, &mean);
  std::vector<double> id, x, z, ux, uy, uz, rel;
  const Particles& p = state.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 d = box.min_image(p.position[i], c0);
    if (!(std::fabs(d.y) < 0.5)) continue;
    id.push_back(double(p.id[i]));
    x.push_back(d.x);
    z.push_back(d.z);
    ux.push_back(u[i].x);
    uy.push_back(u[i].y);
    uz.push_back(u[i].z);
    rel.push_back(mean > 0 ? norm(u[i]) / mean : 0.0);
  }
  write_csv(path,
            "particles within 0.5 d of the xz plane through c0 (the paper's Fig. 2): id, offset x, z from c0 (d, minimum "
            "image), displacement from the initial state u (d), u_rel = |u| / <|u|> over all particles",
            {{"id", &id}, {"x", &x}, {"z", &z}, {"u_x", &ux}, {"u_y", &uy}, {"u_z", &uz}, {"u_rel", &rel}});
}

// Particles of one state with the arrays of the paper's Fig. 2 (displacement from the initial state).
void write_state_vtu(const std::string& path, const StateSnapshot& state, const StateSnapshot& initial, const Box& box) {
  const Particles& p = state.particles;
  const std::size_t n = p.size();
  std::vector<double> count(n, 0.0), fsum(n, 0.0);
  std::vector<std::size_t> index_of(n);
  for (std::size_t i = 0; i < n; ++i) index_of[p.id[i]] = i;
  state.contact_source()([&](const ContactRecord& c) {
    const double fn = norm(c.normal_force);
    for (std::int64_t id : {c.id_i, c.id_j}) {
      count[index_of[id]] += 1;
      fsum[index_of[id]] += fn;
    }
  });
  VtuArray id{"id", 1, {}, true}, radius{"radius", 1, {}}, disp{"displacement", 3, {}}, rel{"displacement_relative", 1, {}},
      contacts{"contacts", 1, count, true}, force{"force", 3, {}}, normal{"normal_force_sum", 1, fsum};
  double mean = 0;
  const std::vector<Vec3> u = displacements(state, initial, box, &mean);
  for (std::size_t i = 0; i < n; ++i) {
    id.values.push_back(double(p.id[i]));
    radius.values.push_back(p.radius[i]);
    for (double c : {u[i].x, u[i].y, u[i].z}) disp.values.push_back(c);
    rel.values.push_back(mean > 0 ? norm(u[i]) / mean : 0.0);
    for (double c : {p.force[i].x, p.force[i].y, p.force[i].z}) force.values.push_back(c);
  }
  std::vector<Vec3> pts(n);
  for (std::size_t i = 0; i < n; ++i) pts[i] = {box.wrap(p.position[i].x), box.wrap(p.position[i].y), box.wrap(p.position[i].z)};
  write_vtu(path, pts, {id, radius, disp, rel, contacts, force, normal}, {{"box_length", box.length}});
}

}  // namespace

// c0's position in the final state, wrapped into the box: the analysis origin.
Vec3 centre_position(const ProtocolResult& r) {
  const Particles& p = r.final_state.particles;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.id[i] == r.c0_id) return {r.box.wrap(p.position[i].x), r.box.wrap(p.position[i].y), r.box.wrap(p.position[i].z)};
  throw Error("the centre particle is missing from the final state");
}

// The state files output.* keeps (the field files: cg.save_field is the field stage's); returns their names.
std::vector<std::string> write_state_files(const Config& cfg, const ProtocolResult& r, const std::filesystem::path& dir) {
  std::vector<std::string> files;
  if (cfg.output.contacts) {
    std::vector<ContactRecord> unfolded;  // a wedge state's list, one state at a time
    write_contacts((dir / "initial.contacts").string(), r.initial.contact_list(unfolded), r.box);
    write_contacts((dir / "final.contacts").string(), r.final_state.contact_list(unfolded), r.box);
    files.insert(files.end(), {"initial.contacts", "final.contacts"});
  }
  if (cfg.output.vtu) {
    write_state_vtu((dir / "initial.vtu").string(), r.initial, r.initial, r.box);
    write_state_vtu((dir / "final.vtu").string(), r.final_state, r.initial, r.box);
    write_pvd((dir / "states.pvd").string(), {{0.0, "initial.vtu"}, {1.0, "final.vtu"}});  // both states as one series
    files.insert(files.end(), {"initial.vtu", "final.vtu", "states.pvd"});
  }
  write_displacement_slab((dir / "displacement_slab.csv").string(), r.final_state, r.initial, r.box, centre_position(r));
  files.insert(files.end(), {"displacement_slab.csv", "log.txt"});
  return files;
}


}  // namespace greenpack
