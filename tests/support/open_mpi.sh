# shellcheck shell=bash
# Sourced by the tests that run mpirun: Open MPI refuses root unless told, and counts its
# slots by cores, where the tests run more ranks than a small machine has cores.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
