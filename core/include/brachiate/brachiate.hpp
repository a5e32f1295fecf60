#pragma once
// Everything a user of the core library may call.
#include <brachiate/animation.hpp>
#include <brachiate/blend_solver.hpp>
#include <brachiate/body_mesh.hpp>
#include <brachiate/error.hpp>
#include <brachiate/export.hpp>
#include <brachiate/keyframe_solver.hpp>
#include <brachiate/physics_solver.hpp>
#include <brachiate/planner.hpp>
#include <brachiate/quality.hpp>
#include <brachiate/reach_graph.hpp>
#include <brachiate/replanner.hpp>
#include <brachiate/rig.hpp>
#include <brachiate/sampling.hpp>
#include <brachiate/scene.hpp>
#include <brachiate/scene_io.hpp>
#include <brachiate/solver.hpp>
