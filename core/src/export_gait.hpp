#pragma once
// The gait a swing was animated with, for the exports: its own, but for a ricochetal swing no
// tangent flight joins, which swung continuously (SwingDiagnostics::note says so). The exports
// wrote the gait asked for, so such a swing read "ricochetal" in Blender with no flight in it.
#include <brachiate/animation.hpp>

namespace brachiate::detail {
inline Gait animated_gait(const SwingRecord& r) { return r.diagnostics.note.empty() ? r.swing.gait : r.diagnostics.gait; }
}  // namespace brachiate::detail
