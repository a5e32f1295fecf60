#include <brachiate/error.hpp>
#include <brachiate/view.hpp>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkPointData.h>

#include "atomic_file.hpp"
#include "vtk_image.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace brachiate::view {

void Image::save_png(const std::filesystem::path& file) const {
  vtkNew<vtkImageData> img;
  img->SetDimensions(width, height, 1);
  img->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* dst = static_cast<std::uint8_t*>(img->GetScalarPointer());
  // VTK images start at the bottom row.
  for (int y = 0; y < height; ++y)
    std::copy_n(&rgb[static_cast<std::size_t>((height - 1 - y) * width * 3)], width * 3, dst + static_cast<std::size_t>(y * width * 3));
  // Encoded in memory, then written beside the target and renamed over it: a failed write leaves
  // an existing PNG as it was (vtkPNGWriter deletes it), and VTK prints nothing of its own.
  vtkNew<vtkPNGWriter> w;
  w->WriteToMemoryOn();
  w->SetInputData(img);
  w->Write();
  vtkUnsignedCharArray* bytes = w->GetResult();
  if (w->GetErrorCode() != 0 || !bytes || bytes->GetNumberOfValues() == 0)
    throw IoError(file.string() + ": could not encode the PNG; the existing file is unchanged");
  detail::write_file_atomically(
      file, std::string_view(reinterpret_cast<const char*>(bytes->GetPointer(0)),
                             static_cast<std::size_t>(bytes->GetNumberOfValues())));
}

Image Image::load_png(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) throw IoError(file.string() + ": no such file");
  vtkNew<vtkPNGReader> r;
  if (!r->CanReadFile(file.string().c_str())) throw IoError(file.string() + ": not a PNG file");
  r->SetFileName(file.string().c_str());
  r->Update();
  return image_from_vtk(r->GetOutput());
}

Image image_from_vtk(vtkImageData* img) {
  int dims[3];
  img->GetDimensions(dims);
  const int comps = img->GetNumberOfScalarComponents();
  Image out;
  out.width = dims[0];
  out.height = dims[1];
  out.rgb.resize(static_cast<std::size_t>(out.width * out.height * 3));
  const auto* src = static_cast<const std::uint8_t*>(img->GetScalarPointer());
  for (int y = 0; y < out.height; ++y) {
    std::uint8_t* row = &out.rgb[static_cast<std::size_t>((out.height - 1 - y) * out.width * 3)];
    const std::uint8_t* in = src + static_cast<std::size_t>(y * out.width * comps);
    if (comps == 3) {  // a rendered frame: whole rows at once
      std::copy_n(in, out.width * 3, row);
      continue;
    }
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < 3; ++c) row[x * 3 + c] = in[x * comps + std::min(c, comps - 1)];
  }
  return out;
}

Comparison compare(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height)
    throw InvalidArgument("compare: images are " + std::to_string(a.width) + "x" + std::to_string(a.height) + " and " +
                          std::to_string(b.width) + "x" + std::to_string(b.height) + "; they must be the same size");
  Comparison c;
  c.difference = a;
  const int B = 16;
  const int bx = (a.width + B - 1) / B, by = (a.height + B - 1) / B;
  std::vector<double> block_sum(static_cast<std::size_t>(bx * by), 0.0);
  std::vector<int> block_n(static_cast<std::size_t>(bx * by), 0);
  double total = 0.0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      double px = 0;
      for (int ch = 0; ch < 3; ++ch) {
        const auto i = static_cast<std::size_t>((y * a.width + x) * 3 + ch);
        const int d = std::abs(int(a.rgb[i]) - int(b.rgb[i]));
        px += d;
        c.difference.rgb[i] = static_cast<std::uint8_t>(std::min(255, 4 * d));
      }
      px /= 3.0 * 255.0;
      total += px;
      const auto k = static_cast<std::size_t>((y / B) * bx + x / B);
      block_sum[k] += px;
      ++block_n[k];
    }
  c.global = total / (static_cast<double>(a.width) * a.height);
  for (std::size_t k = 0; k < block_sum.size(); ++k)
    if (block_n[k]) c.worst_block = std::max(c.worst_block, block_sum[k] / block_n[k]);
  // The block term is scaled so that one changed block among many still counts, yet noise
  // spread thinly over the image does not dominate.
  c.error = std::max(c.global, 0.25 * c.worst_block);
  return c;
}

}  // namespace brachiate::view
