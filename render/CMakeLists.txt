# Off-screen rendering of envs/ Scenes (OSMesa, core-profile OpenGL 3.3), frame text (FreeType),
# PNG frames (libpng) and videos (FFmpeg: H.264 MP4, GIF). render/ draws Scenes only: it knows no environment or engine.
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)  # frame text (font.cc only)
# GLOBAL: tests decode the videos with FFmpeg directly, as an independent check.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET GLOBAL osmesa)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET GLOBAL libavcodec libavformat libswscale libavutil)

add_library(cipg_render STATIC view.cc font.cc stroke_font.cc tessellator.cc renderer.cc png.cc video.cc output.cc episodes.cc)
# Not installed: the renderer's internals font.h, stroke_font.h, tessellator.h.
cipg_library(cipg_render render HEADERS view.h renderer.h png.h video.h output.h episodes.h)
# OSMesa only, never OpenGL::GL: libOSMesa exports the GL API itself (docs/rendering.md)
target_link_libraries(cipg_render PUBLIC cipg_envs PRIVATE PkgConfig::OSMESA PkgConfig::FFMPEG PNG::PNG Freetype::Freetype)
