// The undo journal of SoftBodySimulation's step (members of its Impl, soft_body_impl.hpp): a step
// that would leave the probe's axis inside material is put back and taken again with the probe
// held where it was (docs/design.md, "Deformable simulation").

#include "soft_body_impl.hpp"

namespace sensei::engine {

void SoftBodySimulation::Impl::begin_undo() {
  saved_bodies.resize(bodies.size());
  saved_flags.resize(bodies.size());
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    saved_bodies[b].taken = false;
    saved_flags[b] = {bodies[b].awake, bodies[b].touched, bodies[b].frozen};
  }
  added_cells.clear();
  saved_probe_cells = probe_cells;
  saved_held_cells = held_cells;
  saved_probe = probe;
  saved_steps = steps;
}

void SoftBodySimulation::Impl::save_body(std::size_t b) {
  SavedBody& saved = saved_bodies[b];
  if (saved.taken) return;
  saved.taken = true;
  const Body& body = bodies[b];
  const btSoftBody& soft = *body.soft;
  const int nodes = soft.m_nodes.size();
  saved.x.resize(nodes);
  saved.v.resize(nodes);
  saved.im.resize(nodes);
  for (int n = 0; n < nodes; ++n) {
    saved.x[n] = soft.m_nodes[n].m_x;
    saved.v[n] = soft.m_nodes[n].m_v;
    saved.im[n] = soft.m_nodes[n].m_im;
  }
  saved.update_constants = soft.m_bUpdateRtCst;
  saved.solver_ready = body.solver_ready;
  saved.bounds = body.bounds;
  saved.positions = body.positions;
  saved.region_limited = body.region_limited;
  saved.region_lists_stale = body.region_lists_stale;
  saved.active = body.active;
  saved.kicked = body.kicked;
  saved.own_im = body.own_im;
  saved.link_c0 = body.link_c0;
}

void SoftBodySimulation::Impl::undo() {
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    Body& body = bodies[b];
    body.awake = saved_flags[b].awake;
    body.touched = saved_flags[b].touched;
    body.frozen = saved_flags[b].frozen;
    const SavedBody& saved = saved_bodies[b];
    if (!saved.taken) continue;
    btSoftBody& soft = *body.soft;
    for (int n = 0; n < soft.m_nodes.size(); ++n) {
      btSoftBody::Node& node = soft.m_nodes[n];
      node.m_x = saved.x[n];
      node.m_v = saved.v[n];
      node.m_im = saved.im[n];
      node.m_f.setZero();
    }
    // A body first stepped in the refused step sets its solver up again at its next step, from
    // the same rest state.
    soft.m_bUpdateRtCst = saved.update_constants;
    body.solver_ready = saved.solver_ready;
    body.bounds = saved.bounds;
    body.positions = saved.positions;
    body.region_limited = saved.region_limited;
    body.region_lists_stale = true;  // rebuilt from `active` at the next substep
    body.active = saved.active;
    body.kicked = saved.kicked;
    body.own_im = saved.own_im;
    if (saved.solver_ready) body.link_c0 = saved.link_c0;
    body.all_tet_boxes_stale = true;
    body.stale_tets.clear();
  }
  for (const auto& [b, cell] : added_cells) displaced_cells[b].erase(cell);
  added_cells.clear();
  probe_cells = saved_probe_cells;
  held_cells = saved_held_cells;
  probe = saved_probe;
  steps = saved_steps;
}

void SoftBodySimulation::Impl::stop_material() {
  for (Body& body : bodies) {
    for (int n = 0; n < body.soft->m_nodes.size(); ++n) body.soft->m_nodes[n].m_v.setZero();
  }
}

}  // namespace sensei::engine
