# simulator/: the world process itself. recorder/, viewer/, plot/: the run-log tools that
# record a run into run.db and show, export and plot it afterwards.
add_subdirectory(simulator)
add_subdirectory(recorder)
add_subdirectory(viewer)
add_subdirectory(plot)
