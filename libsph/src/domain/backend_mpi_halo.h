/*
 * backend_mpi_halo.h - the MPI backend's halos: other processes' particles
 * within the list radius, with this process's periodic images
 * (backend_mpi_halo.c).
 */
#ifndef SPH_BACKEND_MPI_HALO_H
#define SPH_BACKEND_MPI_HALO_H

#include "domain/backend_mpi_part.h"

int mpi_halo_build(sph_sim *sim);
void mpi_halo_refresh(sph_sim *sim);
void mpi_halo_copy(sph_sim *sim, double *arr);
void mpi_halo_copy_set(sph_sim *sim, double *const *arr, int count);
void mpi_halo_copy_begin(sph_sim *sim, double *const *arr, int count);
void mpi_halo_copy_end(sph_sim *sim);
void mpi_halo_progress(sph_sim *sim);
size_t mpi_halo_local(const sph_sim *sim);
void mpi_halo_free(mpi_halo_plan *plan);

#endif
