// Compiled (syntax only) by the tests Layers.* in the control layer's include context, the one
// ridelab_control's own files are compiled in: its own headers and those of the layers it links
// are found; with RIDELAB_INCLUDE_ABOVE a header of metrics/, a layer above control/, is not.
#include "ridelab/control/h2.hpp"
#include "ridelab/linalg/riccati.hpp"
#include "ridelab/model/plant.hpp"
#include "ridelab/text.hpp"
#ifdef RIDELAB_INCLUDE_ABOVE
#include "ridelab/metrics/peaks.hpp"
#endif
