#pragma once
// Bullet 3.24's deformable world (btDeformableMultiBodyDynamicsWorld + btDeformableBodySolver)
// driven on cube6 as solver_bench's BM_BulletDeformable rows drive it: Sensei's rest tetrahedra
// (SoftBodySimulation::rest_mesh; pinned nodes mass 0, lumped masses, links on the tet edges,
// which Bullet needs for its node tree), no gravity (Sensei has none), the probe a kinematic
// capsule (r 1 cm, 0.6 m, apex of its rounded end on the tip, as Sensei's) at the same step poses
// (step_poses), interpolated over Bullet's steps. Its world holds only the objects the probe's box
// meets (reached_objects); two or more touching bodies also collide with each other (VF_DD).
//
// ONE Bullet setting is used: the research runs' best at keeping the axis out (0.4 x 0.4 x
// 0.1 m slab, 243 nodes, pushed 2 s at 0.1 m/s): linear elasticity, E 50 kPa, nu 0.45, damping
// 0.05 and 0.05, implicit with projection, 4 Bullet steps per 1/60 s, 10 contact iterations, ERP
// 0.1, soft margin 2 mm, SDF_RD | SDF_RDF contact; here with a looser CG tolerance and a zeroed
// stack before every Bullet step (both explained in bullet_deformable_world.cpp). Its material is
// not Sensei's (links with a stiffness): compare pass-throughs, blow-ups, node speeds and CPU, not
// volumes. The research's other runs (deepest axis point in material, > 1 cm = through; "side":
// probe lying across the slab): linear, 1 step/frame: face 4.8 ms/frame, 15 mm (through at
// 1.77 s), side 6.7 ms, 14 mm (0.82 s), with 50 iterations and ERP 0.3 face 14 mm; linear, 4 steps
// (this one): face 16 ms, 14 mm only at 1.95 s (19 cm pushed), side 20 ms, 0 mm; Neo-Hookean
// implicit, 4 steps: face 14 ms, 0 mm, side blew up (4e5 m/s); Neo-Hookean explicit, 10 / 20
// steps: face 25 / 33 ms, side 47 ms, all 0 mm; linear, 1 step, 2.5 cm lattice (1,445 nodes):
// 79 ms/frame, 22 mm (1.13 s).
//
// Bullet keeps something from one world to the next in a process, and two two-body worlds on two
// threads changed each other's results: run each path in a process of its own (solver_bench's
// bullet_results does).

#include <vector>

#include "sensei/engine/geometry.hpp"
#include "solver_bench_support.hpp"

namespace sensei::bench {

/// The cube6 objects (indices into scene().objects, ascending) whose rest box the probe's box (its
/// axis segment grown by kRadius on every side) meets at one of `poses` at least: the bodies
/// run_bullet puts in its world for those poses.
std::vector<int> reached_objects(const std::vector<engine::Pose>& poses);

/// Pushes the probe along the waypoints `path` (cut into step_poses(path), one 1/60 s step each)
/// through a fresh Bullet world holding the reached_objects of those poses. Returns, over the
/// steps: max_depth (m), the deepest probe-axis point inside a deformed body (axis sampled every
/// r/4, depth = distance to that body's nearest boundary face) and first_through, the first step
/// deeper than kRadius (-1: none); fastest (m/s), the fastest node; blow_up, a node not finite or
/// more than 1 m outside its body's rest box (the path stops after that step); cpu, cpu_max (s),
/// this thread's CPU for all steps and for the costliest one; steps; wall (s), the whole call;
/// and at the end: deformation (per scene object, m^3: sum over tets of |volume - rest volume|;
/// 0 for the objects not simulated), bodies (reached_objects) and hash (FNV-1a of every body's
/// final node positions, in bodies' order). features and refused stay empty / 0.
PathResult run_bullet(const std::vector<engine::Pose>& path);

}  // namespace sensei::bench
