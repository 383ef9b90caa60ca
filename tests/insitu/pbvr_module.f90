! Fortran bindings for the part of pbvr/pbvr.h a solver needs, written with
! iso_c_binding against the C header (the library holds nothing Fortran-specific).
! Copy this module into a solver, or extend it call by call from the header.
module pbvr
  use iso_c_binding
  implicit none

  integer(c_int32_t), parameter :: PBVR_STATUS_OK = 0
  integer(c_int32_t), parameter :: PBVR_STATUS_INVALID_ARGUMENT = 1
  integer(c_int32_t), parameter :: PBVR_STATUS_INVALID_HANDLE = 2
  integer(c_int32_t), parameter :: PBVR_STATUS_INVALID_MESH = 3
  integer(c_int32_t), parameter :: PBVR_BACKEND_AUTO = 0, PBVR_BACKEND_CPU = 1
  integer(c_int32_t), parameter :: PBVR_TYPE_FLOAT32 = 0, PBVR_TYPE_FLOAT64 = 1
  integer(c_int32_t), parameter :: PBVR_TYPE_INT32 = 2, PBVR_TYPE_INT64 = 3

  type, bind(c) :: pbvr_array
    type(c_ptr) :: data = c_null_ptr
    integer(c_int32_t) :: type = 0
    integer(c_int64_t) :: count = 0
    integer(c_int64_t) :: stride_bytes = 0
  end type

  type, bind(c) :: pbvr_frame_stats
    integer(c_int64_t) :: cells
    integer(c_int64_t) :: particles_generated, particles_emitted, particles_projected
    integer(c_int64_t) :: bytes_uploaded, bytes_downloaded, bytes_converted
    real(c_double) :: total_ms
    integer(c_int32_t) :: frames_averaged
    real(c_double) :: gpu_ms
    integer(c_int64_t) :: particle_budget
    real(c_double) :: render_ms, solver_ms, interval_ms, target_ms, share
    real(c_double) :: estimated_rmse
    integer(c_int32_t) :: stopped_by
    real(c_double) :: frame_ms
    integer(c_int32_t) :: skipped
    integer(c_int64_t) :: skipped_calls
  end type

  ! The C enums are ints: the status comes back as integer(c_int).
  interface
    integer(c_int) function pbvr_context_create(backend, flags, ctx) bind(c)
      import :: c_int, c_int32_t, c_int64_t
      integer(c_int32_t), value :: backend, flags
      integer(c_int64_t), intent(out) :: ctx
    end function
    integer(c_int) function pbvr_context_destroy(ctx) bind(c)
      import :: c_int, c_int64_t
      integer(c_int64_t), value :: ctx
    end function
    type(c_ptr) function pbvr_error_message(ctx) bind(c)
      import :: c_ptr, c_int64_t
      integer(c_int64_t), value :: ctx
    end function
    integer(c_int) function pbvr_share_mesh(ctx, x, y, z, tets, cell_count) bind(c)
      import :: c_int, c_int64_t, pbvr_array
      integer(c_int64_t), value :: ctx, cell_count
      type(pbvr_array), intent(in) :: x, y, z, tets
    end function
    integer(c_int) function pbvr_share_field(ctx, name, values) bind(c)
      import :: c_int, c_int64_t, c_char, pbvr_array
      integer(c_int64_t), value :: ctx
      character(kind=c_char), intent(in) :: name(*)
      type(pbvr_array), intent(in) :: values
    end function
    integer(c_int) function pbvr_update_field(ctx, name) bind(c)
      import :: c_int, c_int64_t, c_char
      integer(c_int64_t), value :: ctx
      character(kind=c_char), intent(in) :: name(*)
    end function
    integer(c_int) function pbvr_set_image_size(ctx, width, height) bind(c)
      import :: c_int, c_int32_t, c_int64_t
      integer(c_int64_t), value :: ctx
      integer(c_int32_t), value :: width, height
    end function
    integer(c_int) function pbvr_set_time_budget(ctx, ms_per_frame, share) bind(c)
      import :: c_int, c_int64_t, c_double
      integer(c_int64_t), value :: ctx
      real(c_double), value :: ms_per_frame, share
    end function
    integer(c_int) function pbvr_render(ctx) bind(c)
      import :: c_int, c_int64_t
      integer(c_int64_t), value :: ctx
    end function
    integer(c_int) function pbvr_frame_due(ctx, due) bind(c)
      import :: c_int, c_int32_t, c_int64_t
      integer(c_int64_t), value :: ctx
      integer(c_int32_t), intent(out) :: due
    end function
    integer(c_int) function pbvr_get_frame_stats(ctx, stats) bind(c)
      import :: c_int, c_int64_t, pbvr_frame_stats
      integer(c_int64_t), value :: ctx
      type(pbvr_frame_stats), intent(out) :: stats
    end function
    integer(c_int) function pbvr_write_png(ctx, path) bind(c)
      import :: c_int, c_int64_t, c_char
      integer(c_int64_t), value :: ctx
      character(kind=c_char), intent(in) :: path(*)
    end function
  end interface

contains

  ! A view of a contiguous Fortran array (the caller keeps it alive: target).
  function pbvr_view(data, type, count, stride_bytes) result(view)
    type(c_ptr), intent(in) :: data
    integer(c_int32_t), intent(in) :: type
    integer(c_int64_t), intent(in) :: count
    integer(c_int64_t), intent(in), optional :: stride_bytes
    type(pbvr_array) :: view
    view%data = data
    view%type = type
    view%count = count
    view%stride_bytes = 0
    if (present(stride_bytes)) view%stride_bytes = stride_bytes
  end function

  ! The context's message as a Fortran string.
  function pbvr_message(ctx) result(text)
    integer(c_int64_t), intent(in) :: ctx
    character(len=:), allocatable :: text
    character(kind=c_char), pointer :: chars(:)
    integer :: n
    interface
      integer(c_size_t) function strlen(s) bind(c)
        import :: c_ptr, c_size_t
        type(c_ptr), value :: s
      end function
    end interface
    type(c_ptr) :: p
    p = pbvr_error_message(ctx)
    n = int(strlen(p))
    call c_f_pointer(p, chars, [n])
    allocate(character(len=n) :: text)
    text = transfer(chars(1:n), text)
  end function
end module pbvr
