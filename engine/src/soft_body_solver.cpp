// The link solver of SoftBodySimulation (members of its Impl, soft_body_impl.hpp): Bullet's
// prediction and link constraints on compact arrays, with the arithmetic of Bullet 3.24 in its
// order (docs/design.md, "Deformable simulation").

#include "soft_body_impl.hpp"

namespace sensei::engine {

void SoftBodySimulation::Impl::predict_motion(Body& body, btScalar dt) {
  btSoftBody& soft = *body.soft;
  if (soft.m_bUpdateRtCst) {
    soft.predictMotion(dt);
    return;
  }
  btSoftBody::SolverState& sst = soft.m_sst;
  sst.sdt = dt * soft.m_cfg.timescale;
  sst.isdt = 1 / sst.sdt;
  sst.velmrg = sst.sdt * 3;
  sst.radmrg = soft.getCollisionShape()->getMargin();
  sst.updmrg = sst.radmrg * (btScalar)0.25;
  const btVector3 gravity_dv = soft.m_worldInfo->m_gravity * sst.sdt;
  const btScalar clamp_dv = soft.m_worldInfo->m_maxDisplacement / sst.sdt;
  const bool only_moving = restricted(body);
  const int count = only_moving ? static_cast<int>(body.active_nodes.size()) : soft.m_nodes.size();
  for (int k = 0; k < count; ++k) {
    btSoftBody::Node& n = soft.m_nodes[only_moving ? body.active_nodes[k] : k];
    if (n.m_im > 0) n.m_v += gravity_dv;  // addVelocity
    n.m_q = n.m_x;
    btVector3 dv = n.m_f * n.m_im * sst.sdt;
    for (int c = 0; c < 3; ++c) {
      if (dv[c] > clamp_dv) dv[c] = clamp_dv;
      if (dv[c] < -clamp_dv) dv[c] = -clamp_dv;
    }
    n.m_v += dv;
    n.m_x += n.m_v * sst.sdt;
    n.m_f = btVector3(0, 0, 0);
  }
}

void SoftBodySimulation::Impl::prepare_solver(Body& body) {
  btSoftBody& soft = *body.soft;
  const int links = soft.m_links.size(), nodes = soft.m_nodes.size();
  const btSoftBody::Node* base = &soft.m_nodes[0];
  body.link_a.resize(links);
  body.link_b.resize(links);
  body.link_c0.resize(links);
  body.link_c1.resize(links);
  body.link_klst.resize(links);
  body.node_link_start.assign(nodes + 1, 0);
  // Gauss-Seidel order without the waiting: a link's wave is one more than the latest wave of
  // an earlier link sharing a node with it. Links of one wave share no node, so solving wave
  // after wave (Bullet's order within a wave) gives every node the same updates in the same
  // order, reading the same values: bit-identical, but independent links follow each other
  // instead of chains that wait on the previous link's division.
  std::vector<int> wave(links), node_wave(nodes, 0);
  int waves = 0;
  for (int l = 0; l < links; ++l) {
    const int a = static_cast<int>(soft.m_links[l].m_n[0] - base);
    const int b = static_cast<int>(soft.m_links[l].m_n[1] - base);
    wave[l] = std::max(node_wave[a], node_wave[b]) + 1;
    node_wave[a] = node_wave[b] = wave[l];
    waves = std::max(waves, wave[l]);
  }
  std::vector<int> wave_start(waves + 2, 0);
  for (int l = 0; l < links; ++l) ++wave_start[wave[l] + 1];
  for (int w = 0; w <= waves; ++w) wave_start[w + 1] += wave_start[w];
  std::vector<int> order(links);
  for (int l = 0; l < links; ++l) order[wave_start[wave[l]]++] = l;  // stable within a wave
  for (int k = 0; k < links; ++k) {
    const btSoftBody::Link& link = soft.m_links[order[k]];
    const int l = k;
    body.link_a[l] = static_cast<int>(link.m_n[0] - base);
    body.link_b[l] = static_cast<int>(link.m_n[1] - base);
    body.link_c0[l] = link.m_c0;
    body.link_c1[l] = link.m_c1;
    body.link_klst[l] = link.m_material->m_kLST;
    ++body.node_link_start[body.link_a[l] + 1];
    ++body.node_link_start[body.link_b[l] + 1];
  }
  for (int n = 0; n < nodes; ++n) body.node_link_start[n + 1] += body.node_link_start[n];
  body.node_links.resize(body.node_link_start[nodes]);
  std::vector<int> fill(body.node_link_start.begin(), body.node_link_start.end() - 1);
  for (int l = 0; l < links; ++l) {
    body.node_links[fill[body.link_a[l]]++] = l;
    body.node_links[fill[body.link_b[l]]++] = l;
  }
  body.x.resize(3 * static_cast<std::size_t>(nodes));
  body.im.resize(nodes);
  body.compact_synced = false;
  body.solver_ready = true;
}

void SoftBodySimulation::Impl::update_link_constants(Body& body, const std::vector<int>& nodes) {
  const btSoftBody& soft = *body.soft;
  for (int n : nodes) {
    for (int k = body.node_link_start[n]; k < body.node_link_start[n + 1]; ++k) {
      const int l = body.node_links[k];
      body.link_c0[l] = (soft.m_nodes[body.link_a[l]].m_im + soft.m_nodes[body.link_b[l]].m_im) /
                        body.link_klst[l];
    }
  }
}

void SoftBodySimulation::Impl::solve_constraints(
    Body& body, const std::function<void(double* x, const double* im)>& contact, int finer) {
  btSoftBody& soft = *body.soft;
  const int nodes = soft.m_nodes.size(), links = static_cast<int>(body.link_a.size());
  double* x = body.x.data();
  double* im = body.im.data();
  // Held nodes do not move while held: once copied, only the moving nodes need copying again.
  const bool only_moving = restricted(body) && body.compact_synced;
  const int copied = only_moving ? static_cast<int>(body.active_nodes.size()) : nodes;
  for (int k = 0; k < copied; ++k) {
    const int i = only_moving ? body.active_nodes[k] : k;
    const btSoftBody::Node& n = soft.m_nodes[i];
    x[3 * i] = n.m_x.x();
    x[3 * i + 1] = n.m_x.y();
    x[3 * i + 2] = n.m_x.z();
    im[i] = n.m_im;
  }
  body.compact_synced = true;
  const int* la = body.link_a.data();
  const int* lb = body.link_b.data();
  const double* c0 = body.link_c0.data();
  const double* c1 = body.link_c1.data();
  // A body's links share one material (its stiffness times its deformability).
  auto per_substep = [finer](double k) { return 1 - std::pow(1 - k, 1.0 / finer); };
  const btScalar kst =
      finer > 1 && links > 0 ? per_substep(body.link_klst[0]) / body.link_klst[0] : 1;
  // With an active region, only the links with a moving end (the others, between held nodes,
  // have c0 = 0 and would be skipped anyway), in the same order.
  const int* only = body.region_limited ? body.active_links.data() : nullptr;
  const int count = body.region_limited ? static_cast<int>(body.active_links.size()) : links;
  for (int iteration = 0; iteration < soft.m_cfg.piterations; ++iteration) {
    for (int k = 0; k < count; ++k) {
      const int l = only != nullptr ? only[k] : k;
      if (!(c0[l] > 0)) continue;
      double* a = x + 3 * la[l];
      double* b = x + 3 * lb[l];
      const double dx = b[0] - a[0], dy = b[1] - a[1], dz = b[2] - a[2];
      const double len = dx * dx + dy * dy + dz * dz;
      if (c1[l] + len > SIMD_EPSILON) {
        const double k = ((c1[l] - len) / (c0[l] * (c1[l] + len))) * kst;
        const double ka = k * im[la[l]];
        a[0] -= dx * ka;
        a[1] -= dy * ka;
        a[2] -= dz * ka;
        const double kb = k * im[lb[l]];
        b[0] += dx * kb;
        b[1] += dy * kb;
        b[2] += dz * kb;
      }
    }
    contact(x, im);
  }
  const btScalar vc =
      soft.m_sst.isdt * (finer > 1 ? 1 - per_substep(soft.m_cfg.kDP) : 1 - soft.m_cfg.kDP);
  // A held node's x is its m_x and its m_q is not current: it keeps its zero velocity.
  const bool write_moving = restricted(body);
  const int written = write_moving ? static_cast<int>(body.active_nodes.size()) : nodes;
  for (int k = 0; k < written; ++k) {
    const int i = write_moving ? body.active_nodes[k] : k;
    btSoftBody::Node& n = soft.m_nodes[i];
    n.m_x = btVector3(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
    n.m_v = (n.m_x - n.m_q) * vc;
    n.m_f = btVector3(0, 0, 0);
  }
}

}  // namespace sensei::engine
