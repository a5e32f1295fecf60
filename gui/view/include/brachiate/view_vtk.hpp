#pragma once
// For programs that show the view in a VTK window of their own (the editor). This header, unlike
// view.hpp, hands out a VTK type.
#include <brachiate/view.hpp>

class vtkRenderer;

namespace brachiate::view {

vtkRenderer* renderer_of(SceneView& view);

}  // namespace brachiate::view
