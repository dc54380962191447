# The plot library's tests link it and GoogleTest only: their data are made
# in the tests. TBB::tbb is linked for one reason: OpenCV loads libtbb, and
# under the tsan preset that must be the instrumented oneTBB
# (third_party_notes/onetbb-tsan.md); naming it here puts that one first.
foreach(unit colour figure figure_grid heat_map heat_map_layout legend opencv_serial
        panel_layout png range raster text ticks)
  jcsweep_add_test(${unit}_test.cc DEPS jcsweep_plot TBB::tbb)
endforeach()
