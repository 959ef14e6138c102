# pbd_render: off-screen drawing (docs/rendering.md). GL, EGL and Embree stay private: no public
# render header includes them.
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(embree 3 REQUIRED)
find_package(PkgConfig REQUIRED)
# Dear ImGui (review panels, render/panels.cc): the packaged libimgui.a includes imgui_impl_opengl3.
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)

pbd_layer(pbd_render)
target_link_libraries(pbd_render
  PUBLIC pbd_core
  PRIVATE OpenGL::OpenGL OpenGL::EGL opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio embree PkgConfig::IMGUI)
target_include_directories(pbd_render SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
