# The paper: Fig. 2, `cipg reproduce` and REPORT.md as a table of the paper's claims, on the run engine.
add_library(cipg_paper STATIC fig2.cc reproduce.cc readings.cc report.cc report_data.cc claims.cc verdict.cc counts.cc
            numbers.cc sensitivity.cc figures.cc profiles.cc ablations.cc gallery.cc)
target_link_libraries(cipg_paper PUBLIC cipg_experiments PRIVATE $<BUILD_INTERFACE:cipg_options>)
