// The float build of the firmware algorithms (tcu::FloatArith).
#include "tcu/launch_controller_impl.hpp"
#include "tcu/rx_monitor_impl.hpp"

namespace dct::tcu {
template class RxMonitor<FloatArith>;
template class LaunchController<FloatArith>;
}  // namespace dct::tcu
