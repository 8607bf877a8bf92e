# SPDX-License-Identifier: MIT
bristle_add_test(render_renderer_test SOURCES renderer_test.cpp LIBS bristle_render)
bristle_add_test(render_mesh_test SOURCES mesh_test.cpp LIBS bristle_render)
bristle_add_test(render_png_io_test SOURCES png_io_test.cpp LIBS bristle_render)
bristle_add_test(render_video_test SOURCES video_test.cpp LIBS bristle_render bristle_test_support)
bristle_add_test(render_frame_writer_test SOURCES frame_writer_test.cpp LIBS bristle_render bristle_test_support)
bristle_add_test(render_figure_test SOURCES figure_test.cpp LIBS bristle_render)
bristle_add_test(render_heatmap_test SOURCES heatmap_test.cpp LIBS bristle_render)
bristle_add_test(render_obstacles_test SOURCES obstacles_test.cpp LIBS bristle_render)
# Suites are named render_* so that `ctest -R render` selects exactly these tests.
