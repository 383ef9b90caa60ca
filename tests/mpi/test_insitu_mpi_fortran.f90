! pbvr/pbvr_mpi.h from a Fortran MPI program: each rank builds its slab of a
! box of (n-1)^3 cubes (double coordinates as one (3, points) array, so
! strided; 0-based int32 tets; its cells' global ids as int64), shares it
! with MPI_COMM_WORLD's integer handle, renders, updates the field in place
! and renders again. The particles emitted over all ranks must equal those of
! a one-process pbvr.h context of the whole box (the same particles, keyed by
! global cell id), and rank 0 writes the PNG.
program test_insitu_mpi_fortran
  use iso_c_binding
  use mpi
  use pbvr
  use pbvr_mpi
  implicit none
  integer, parameter :: n = 7, whole_cells = 6 * (n - 1)**3
  integer, parameter :: cut(4, 6) = reshape([0, 1, 3, 7, 0, 3, 2, 7, 0, 2, 6, 7, &
                                             0, 6, 4, 7, 0, 4, 5, 7, 0, 5, 1, 7], [4, 6])
  real(c_double), allocatable, target :: xyz(:, :)
  real(c_float), allocatable, target :: field(:)
  integer(c_int32_t), allocatable, target :: tets(:, :)
  integer(c_int64_t), allocatable, target :: ids(:)
  integer(c_int64_t) :: ctx, one, cells, emitted
  type(pbvr_array) :: x, y, z, t, f, g
  type(pbvr_frame_stats) :: stats
  integer :: rank, ranks, ierr, failures = 0, total

  call MPI_Init(ierr)
  call MPI_Comm_rank(MPI_COMM_WORLD, rank, ierr)
  call MPI_Comm_size(MPI_COMM_WORLD, ranks, ierr)

  ! The whole box on rank 0, in one process.
  if (rank == 0) then
    call build(0, n - 1)
    call views()
    call expect(pbvr_context_create(PBVR_BACKEND_CPU, 0, one) == PBVR_STATUS_OK, "one-process create")
    call expect(pbvr_set_image_size(one, 64, 48) == PBVR_STATUS_OK, "one-process size")
    call expect(pbvr_share_mesh(one, x, y, z, t, int(size(tets, 2), c_int64_t)) == PBVR_STATUS_OK, &
                "one-process mesh")
    call expect(pbvr_share_field(one, "T" // c_null_char, f) == PBVR_STATUS_OK, "one-process field")
    call expect(pbvr_render(one) == PBVR_STATUS_OK, "one-process render")
    call expect(pbvr_get_frame_stats(one, stats) == PBVR_STATUS_OK, "one-process stats")
    call expect(pbvr_context_destroy(one) == PBVR_STATUS_OK, "one-process destroy")
  end if

  ! This rank's slab of cube layers, its cells' ids those of the whole box.
  call build(rank * (n - 1) / ranks, (rank + 1) * (n - 1) / ranks)
  call views()
  call expect(pbvr_mpi_context_create(PBVR_BACKEND_CPU, int(MPI_COMM_WORLD, c_int32_t), ctx) == &
              PBVR_STATUS_OK, "create")
  call expect(pbvr_mpi_set_image_size(ctx, 64, 48) == PBVR_STATUS_OK, "size")
  call expect(pbvr_mpi_share_mesh(ctx, x, y, z, t, int(size(tets, 2), c_int64_t), g) == &
              PBVR_STATUS_OK, "mesh")
  call expect(pbvr_mpi_share_field(ctx, "T" // c_null_char, f) == PBVR_STATUS_OK, "field")
  call expect(pbvr_mpi_render(ctx) == PBVR_STATUS_OK, "render")
  call expect(pbvr_mpi_frame_counts(ctx, cells, emitted) == PBVR_STATUS_OK, "counts")
  call expect(cells == whole_cells, "the whole box's cells")
  if (rank == 0) call expect(emitted == stats%particles_emitted, &
                             "the particles of the one-process frame")
  field = field * 2.0
  call expect(pbvr_mpi_update_field(ctx, "T" // c_null_char) == PBVR_STATUS_OK, "update")
  call expect(pbvr_mpi_render(ctx) == PBVR_STATUS_OK, "render after the update")
  call expect(pbvr_mpi_write_png(ctx, "insitu_mpi_fortran.png" // c_null_char) == PBVR_STATUS_OK, &
              "png")
  call expect(pbvr_mpi_context_destroy(ctx) == PBVR_STATUS_OK, "destroy")

  call MPI_Allreduce(failures, total, 1, MPI_INTEGER, MPI_SUM, MPI_COMM_WORLD, ierr)
  if (rank == 0) print '(a, i0, a, i0, a)', "test_insitu_mpi_fortran, ", ranks, " ranks: ", &
                        total, " check(s) failed"
  call MPI_Finalize(ierr)
  if (total > 0) error stop 1

contains
  ! Cube layers k0 .. k1-1 of the box: their points (numbered from the
  ! layer k0), tets and global cell ids (cubes numbered layer by layer).
  subroutine build(k0, k1)
    integer, intent(in) :: k0, k1
    integer :: i, j, k, c, b, s, p, corner(8)
    if (allocated(xyz)) deallocate(xyz, field, tets, ids)
    allocate(xyz(3, n * n * (k1 - k0 + 1)), field(n * n * (k1 - k0 + 1)))
    allocate(tets(4, 6 * (n - 1)**2 * (k1 - k0)), ids(6 * (n - 1)**2 * (k1 - k0)))
    do k = k0, k1
      do j = 0, n - 1
        do i = 0, n - 1
          p = ((k - k0) * n + j) * n + i + 1
          xyz(:, p) = [real(i, c_double), real(j, c_double), real(k, c_double)] / (n - 1)
          field(p) = real(xyz(1, p) + xyz(2, p) * xyz(3, p), c_float)
        end do
      end do
    end do
    c = 0
    do k = k0, k1 - 1
      do j = 0, n - 2
        do i = 0, n - 2
          do b = 0, 7
            corner(b + 1) = ((k - k0 + ibits(b, 2, 1)) * n + (j + ibits(b, 1, 1))) * n + i + &
                            ibits(b, 0, 1)
          end do
          do s = 1, 6
            c = c + 1
            tets(:, c) = corner(cut(:, s) + 1)
            ids(c) = 6 * ((k * (n - 1) + j) * (n - 1) + i) + s - 1
          end do
        end do
      end do
    end do
  end subroutine

  subroutine views()
    integer(c_int64_t) :: points
    points = size(field)
    x = pbvr_view(c_loc(xyz(1, 1)), PBVR_TYPE_FLOAT64, points, 24_c_int64_t)
    y = pbvr_view(c_loc(xyz(2, 1)), PBVR_TYPE_FLOAT64, points, 24_c_int64_t)
    z = pbvr_view(c_loc(xyz(3, 1)), PBVR_TYPE_FLOAT64, points, 24_c_int64_t)
    t = pbvr_view(c_loc(tets), PBVR_TYPE_INT32, int(size(tets), c_int64_t))
    f = pbvr_view(c_loc(field), PBVR_TYPE_FLOAT32, points)
    g = pbvr_view(c_loc(ids), PBVR_TYPE_INT64, int(size(ids), c_int64_t))
  end subroutine

  subroutine expect(condition, what)
    logical, intent(in) :: condition
    character(len=*), intent(in) :: what
    if (.not. condition) then
      print '(a, i0, a, a)', "rank ", rank, ": FAILED: ", what
      failures = failures + 1
    end if
  end subroutine
end program
