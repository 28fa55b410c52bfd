#include "plugins/lcm/register_lcm.h"

#include "plugins/lcm/lcm_publisher.h"

namespace haystack::lcmio {

void registerLcmComponents(Factory& factory) {
  factory.add<LCMPublisher>("LCMPublisher", "",
                            "broadcasts the needle's state and the surfaces over LCM");
}

}  // namespace haystack::lcmio
