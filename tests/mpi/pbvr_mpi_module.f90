! Fortran bindings for pbvr/pbvr_mpi.h (iso_c_binding), over the pbvr module's
! types (tests/insitu/pbvr_module.f90). The communicator is passed as the
! Fortran integer handle the solver holds (MPI_COMM_WORLD, say).
module pbvr_mpi
  use iso_c_binding
  use pbvr, only: pbvr_array
  implicit none

  integer(c_int32_t), parameter :: PBVR_STATUS_MPI_ERROR = 11

  interface
    integer(c_int) function pbvr_mpi_context_create(backend, fortran_comm, ctx) bind(c)
      import :: c_int, c_int32_t, c_int64_t
      integer(c_int32_t), value :: backend, fortran_comm
      integer(c_int64_t), intent(out) :: ctx
    end function
    integer(c_int) function pbvr_mpi_context_destroy(ctx) bind(c)
      import :: c_int, c_int64_t
      integer(c_int64_t), value :: ctx
    end function
    integer(c_int) function pbvr_mpi_share_mesh(ctx, x, y, z, tets, cell_count, cell_ids) bind(c)
      import :: c_int, c_int64_t, pbvr_array
      integer(c_int64_t), value :: ctx, cell_count
      type(pbvr_array), intent(in) :: x, y, z, tets, cell_ids
    end function
    integer(c_int) function pbvr_mpi_share_field(ctx, name, values) bind(c)
      import :: c_int, c_int64_t, c_char, pbvr_array
      integer(c_int64_t), value :: ctx
      character(kind=c_char), intent(in) :: name(*)
      type(pbvr_array), intent(in) :: values
    end function
    integer(c_int) function pbvr_mpi_update_field(ctx, name) bind(c)
      import :: c_int, c_int64_t, c_char
      integer(c_int64_t), value :: ctx
      character(kind=c_char), intent(in) :: name(*)
    end function
    integer(c_int) function pbvr_mpi_set_image_size(ctx, width, height) bind(c)
      import :: c_int, c_int32_t, c_int64_t
      integer(c_int64_t), value :: ctx
      integer(c_int32_t), value :: width, height
    end function
    integer(c_int) function pbvr_mpi_render(ctx) bind(c)
      import :: c_int, c_int64_t
      integer(c_int64_t), value :: ctx
    end function
    integer(c_int) function pbvr_mpi_write_png(ctx, path) bind(c)
      import :: c_int, c_int64_t, c_char
      integer(c_int64_t), value :: ctx
      character(kind=c_char), intent(in) :: path(*)
    end function
    integer(c_int) function pbvr_mpi_frame_counts(ctx, cells, particles_emitted) bind(c)
      import :: c_int, c_int64_t
      integer(c_int64_t), value :: ctx
      integer(c_int64_t), intent(out) :: cells, particles_emitted
    end function
  end interface
end module pbvr_mpi
