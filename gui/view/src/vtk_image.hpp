#pragma once
// Internal: a VTK image (bottom row first, 1 to 4 channels) as an Image (top row first, RGB).
#include <brachiate/view.hpp>

class vtkImageData;

namespace brachiate::view {
Image image_from_vtk(vtkImageData* img);
}  // namespace brachiate::view
