#pragma once
// Everything a user of the core library may call.
#include <brachiate/error.hpp>
#include <brachiate/planner.hpp>
#include <brachiate/reach_graph.hpp>
#include <brachiate/sampling.hpp>
#include <brachiate/scene.hpp>
#include <brachiate/scene_io.hpp>
