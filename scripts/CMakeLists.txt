# The plotting scripts the commands run (experiments/subprocess.cpp): staged in the build tree as `cmake --install`
# lays them out beside bin/, so that the built, the installed and a moved tree each find their own.
set(runtime_scripts atomic_save.py plot_curves.py plot_history.py plot_posterior.py plot_profile.py plot_study.py)
foreach(script IN LISTS runtime_scripts)
  configure_file(${script} ${PROJECT_BINARY_DIR}/share/aerobpm/scripts/${script} COPYONLY)
  list(APPEND installed_scripts ${CMAKE_CURRENT_SOURCE_DIR}/${script})
endforeach()
install(FILES ${installed_scripts} DESTINATION share/aerobpm/scripts)
