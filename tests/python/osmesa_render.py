"""Runs in the separate environment with PyPI's vtk (no brachiate, no X server): imports a .glb
with vtkGLTFImporter, renders it through OSMesa at the given times and reports, per time, the
centre of every actor's bounds, plus the rendered images.

    VTK_DEFAULT_OPENGL_WINDOW=vtkOSOpenGLRenderWindow python osmesa_render.py FILE.glb OUT_DIR t1 t2 ...
"""

import json
import sys

import vtk
from vtk.util.numpy_support import vtk_to_numpy

glb, out_dir, times = sys.argv[1], sys.argv[2], [float(t) for t in sys.argv[3:]]
importer = vtk.vtkGLTFImporter()
importer.SetFileName(glb)
renderer = vtk.vtkRenderer()
renderer.SetBackground(0.8, 0.85, 0.9)
window = vtk.vtkRenderWindow()
window.SetOffScreenRendering(1)
window.SetMultiSamples(0)
window.SetSize(*[int(v) for v in __import__('os').environ.get('BRACHIATE_OSMESA_SIZE', '320x240').split('x')])
window.AddRenderer(renderer)
importer.SetRenderWindow(window)
importer.Update()
importer.EnableAnimation(0)
report = {"window": window.GetClassName(), "frames": []}
for i, t in enumerate(times):
    importer.UpdateAtTimeValue(t)
    centres = []
    actors = renderer.GetActors()
    actors.InitTraversal()
    for _ in range(actors.GetNumberOfItems()):
        b = actors.GetNextActor().GetBounds()
        centres.append([(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2, b[1] - b[0], b[3] - b[2], b[5] - b[4]])
    renderer.ResetCamera()  # frame the gibbon where it is now
    window.Render()
    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.SetInputBufferTypeToRGB()
    grab.Update()
    png = f"{out_dir}/osmesa_{i}.png"
    writer = vtk.vtkPNGWriter()
    writer.SetFileName(png)
    writer.SetInputConnection(grab.GetOutputPort())
    writer.Write()
    report["frames"].append({"time": t, "actors": centres, "png": png})
print(json.dumps(report))
