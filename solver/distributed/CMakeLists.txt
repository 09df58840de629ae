# One solve over several MPI processes: the partitioned mesh, its halo exchange and loads.
dynstab_library(distributed
  SOURCES src/distributed.cpp
  PUBLIC dynstab::solver dynstab::implicit dynstab::mesh MPI::MPI_CXX)
