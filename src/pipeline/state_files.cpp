// The state files of a run directory (pipeline/state_files.hpp).
#include "pipeline/state_files.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "io/contacts_file.hpp"
#include "io/csv.hpp"
#include "io/vtk.hpp"

namespace greenpack {

namespace {

// The mean length of the particles' displacements from the initial state (minimum image).
double mean_displacement(const StateSnapshot& state, const StateSnapshot& initial, const Box& box) {
  double sum = 0;
  std::size_t n = 0;
  for_each_particle_pair(state, initial, [&](const ParticleRecord& p, const ParticleRecord& p0) {
    sum += norm(box.min_image(p.position, p0.position));
    ++n;
  });
  return n ? sum / double(n) : 0.0;
}

// The paper's Fig. 2 without the particle files: the particles within 0.5 d of the xz plane
// through c0, their offsets from c0 and displacements (a few thousand rows at N = 256 000).
void write_displacement_slab(const std::string& path, const StateSnapshot& state, const StateSnapshot& initial,
                             const Box& box, Vec3 c0) {
  const double mean = mean_displacement(state, initial, box);
  struct Row {
    std::int64_t id;
    Vec3 d, u;
  };
  std::vector<Row> rows;
  for_each_particle_pair(state, initial, [&](const ParticleRecord& p, const ParticleRecord& p0) {
    const Vec3 d = box.min_image(p.position, c0);
    if (std::fabs(d.y) < 0.5) rows.push_back({p.id, d, box.min_image(p.position, p0.position)});
  });
  // in particle order, whichever order the state gives them
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.id < b.id; });
  std::vector<double> id, x, z, ux, uy, uz, rel;
  for (const Row& r : rows) {
    id.push_back(double(r.id));
    x.push_back(r.d.x);
    z.push_back(r.d.z);
    ux.push_back(r.u.x);
    uy.push_back(r.u.y);
    uz.push_back(r.u.z);
    rel.push_back(mean > 0 ? norm(r.u) / mean : 0.0);
  }
  write_csv(path,
            "particles within 0.5 d of the xz plane through c0 (the paper's Fig. 2): id, offset x, z from c0 (d, minimum "
            "image), displacement from the initial state u (d), u_rel = |u| / <|u|> over all particles",
            {{"id", &id}, {"x", &x}, {"z", &z}, {"u_x", &ux}, {"u_y", &uy}, {"u_z", &uz}, {"u_rel", &rel}});
}

// Particles of one state with the arrays of the paper's Fig. 2 (displacement from the initial state).
void write_state_vtu(const std::string& path, const StateSnapshot& state, const StateSnapshot& initial, const Box& box) {
  Particles storage;
  const Particles& p = state.particle_list(storage);  // a full-box output: a wedge state's unfolded here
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
  std::vector<Vec3> u(n);
  for_each_particle_pair(state, initial, [&](const ParticleRecord& q, const ParticleRecord& q0) {
    u[index_of[q.id]] = box.min_image(q.position, q0.position);
  });
  const double mean = mean_displacement(state, initial, box);  // as the slab's, to the last bit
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
  const Vec3 x = r.final_state.particle(r.c0_id).position;
  return {r.box.wrap(x.x), r.box.wrap(x.y), r.box.wrap(x.z)};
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
