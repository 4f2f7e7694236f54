add_library(cipg_core STATIC params.cc io.cc thread_pool.cc interrupt.cc output_folder.cc)
target_link_libraries(cipg_core PUBLIC cipg_options cipg_pcg Threads::Threads)
