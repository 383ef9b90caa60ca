! The in-situ C API from Fortran: a column-major mesh shared in place (double
! coordinates as one (3, n) array, so strided and converted; int32 tets,
! 0-based), a field updated in place, and invalid calls getting their status.
program test_insitu_fortran
  use iso_c_binding
  use pbvr
  implicit none
  integer, parameter :: n = 5, points = n * n * n, cells = 6 * (n - 1)**3
  real(c_double), target :: xyz(3, points)
  real(c_float), target :: field(points)
  integer(c_int32_t), target :: tets(4, cells)
  integer(c_int64_t) :: ctx, dead
  type(pbvr_array) :: x, y, z, t, f
  type(pbvr_frame_stats) :: stats
  integer :: failures = 0, i, j, k, c, b, s, corner(8)
  integer, parameter :: cut(4, 6) = reshape([0, 1, 3, 7, 0, 3, 2, 7, 0, 2, 6, 7, &
                                             0, 6, 4, 7, 0, 4, 5, 7, 0, 5, 1, 7], [4, 6])

  do k = 0, n - 1
    do j = 0, n - 1
      do i = 0, n - 1
        c = (k * n + j) * n + i + 1
        xyz(:, c) = [real(i, c_double), real(j, c_double), real(k, c_double)] / (n - 1)
        field(c) = real(xyz(1, c) + xyz(2, c) * xyz(3, c), c_float)
      end do
    end do
  end do
  c = 0
  do k = 0, n - 2
    do j = 0, n - 2
      do i = 0, n - 2
        do b = 0, 7
          corner(b + 1) = ((k + ibits(b, 2, 1)) * n + (j + ibits(b, 1, 1))) * n + i + ibits(b, 0, 1)
        end do
        do s = 1, 6
          c = c + 1
          tets(:, c) = corner(cut(:, s) + 1)
        end do
      end do
    end do
  end do

  call expect(pbvr_context_create(PBVR_BACKEND_CPU, 0, ctx) == PBVR_STATUS_OK, "create")
  call expect(pbvr_set_image_size(ctx, 64, 48) == PBVR_STATUS_OK, "image size")
  x = pbvr_view(c_loc(xyz(1, 1)), PBVR_TYPE_FLOAT64, int(points, c_int64_t), 24_c_int64_t)
  y = pbvr_view(c_loc(xyz(2, 1)), PBVR_TYPE_FLOAT64, int(points, c_int64_t), 24_c_int64_t)
  z = pbvr_view(c_loc(xyz(3, 1)), PBVR_TYPE_FLOAT64, int(points, c_int64_t), 24_c_int64_t)
  t = pbvr_view(c_loc(tets), PBVR_TYPE_INT32, int(4 * cells, c_int64_t))
  f = pbvr_view(c_loc(field), PBVR_TYPE_FLOAT32, int(points, c_int64_t))

  ! Invalid calls first: each gets its status, the context stays usable.
  call expect(pbvr_render(ctx) == PBVR_STATUS_INVALID_ARGUMENT, "render before sharing")
  call expect(pbvr_share_mesh(ctx, x, y, z, t, int(cells + 1, c_int64_t)) == &
              PBVR_STATUS_INVALID_ARGUMENT, "wrong cell count")
  call expect(index(pbvr_message(ctx), "4 * cell_count") > 0, "message names the count")

  call expect(pbvr_share_mesh(ctx, x, y, z, t, int(cells, c_int64_t)) == PBVR_STATUS_OK, "mesh")
  call expect(pbvr_share_field(ctx, "T" // c_null_char, f) == PBVR_STATUS_OK, "field")
  call expect(pbvr_render(ctx) == PBVR_STATUS_OK, "render")
  call expect(pbvr_get_frame_stats(ctx, stats) == PBVR_STATUS_OK, "stats")
  call expect(stats%cells == cells, "cell count")
  call expect(stats%particles_projected > 0, "particles drawn")
  ! The double, strided coordinates were converted (12 bytes a point); the
  ! int32 tets and the float field were read in place.
  call expect(stats%bytes_converted == 12 * points, "bytes converted")

  field = field * 2.0
  call expect(pbvr_update_field(ctx, "T" // c_null_char) == PBVR_STATUS_OK, "update")
  call expect(pbvr_render(ctx) == PBVR_STATUS_OK, "render after the update")
  call expect(pbvr_get_frame_stats(ctx, stats) == PBVR_STATUS_OK, "stats after the update")
  call expect(stats%bytes_converted == 0, "the update read the field in place")
  call expect(pbvr_write_png(ctx, "insitu_fortran.png" // c_null_char) == PBVR_STATUS_OK, "png")

  dead = ctx
  call expect(pbvr_context_destroy(ctx) == PBVR_STATUS_OK, "destroy")
  call expect(pbvr_render(dead) == PBVR_STATUS_INVALID_HANDLE, "use after destroy")
  call expect(index(pbvr_message(dead), "not a live context") > 0, "handle message")

  if (failures > 0) then
    print '(a, i0, a)', "test_insitu_fortran: ", failures, " check(s) failed"
    error stop 1
  end if
  print '(a)', "test_insitu_fortran: every check passed"

contains
  subroutine expect(condition, what)
    logical, intent(in) :: condition
    character(len=*), intent(in) :: what
    if (.not. condition) then
      print '(a, a)', "FAILED: ", what
      failures = failures + 1
    end if
  end subroutine
end program
