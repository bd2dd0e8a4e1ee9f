#include "dsgx/rooms/rooms_config.h"

#include "dsgx/core/error.h"

namespace dsgx::rooms {

ObjectRoomModel makeObjectRoomModel(const RoomsConfig& config, const std::string& prefix) {
  try {
    return ObjectRoomModel(config.object_room_table, config.floor_probability);
  } catch (const InputError& e) {
    throw InputError("config key '" + config::detail::join(prefix, "object_room_table") +
                     "': " + e.what());
  }
}

void validateRoomsConfig(const RoomsConfig& config, const std::string& prefix) {
  config::validateConfig(config, prefix);
  if (config.min_dilation_m > config.max_dilation_m)
    throw InputError("config key '" + config::detail::join(prefix, "min_dilation_m") + "': " +
                     std::to_string(config.min_dilation_m) + " is above max_dilation_m " +
                     std::to_string(config.max_dilation_m));
  if (config.door_probe_min_height_m > config.door_probe_max_height_m)
    throw InputError("config key '" + config::detail::join(prefix, "door_probe_min_height_m") +
                     "': " + std::to_string(config.door_probe_min_height_m) +
                     " is above door_probe_max_height_m " +
                     std::to_string(config.door_probe_max_height_m));
  if (config.min_doorway_persistence_m > config.min_room_persistence_m)
    throw InputError("config key '" + config::detail::join(prefix, "min_doorway_persistence_m") +
                     "': " + std::to_string(config.min_doorway_persistence_m) +
                     " is above min_room_persistence_m " +
                     std::to_string(config.min_room_persistence_m));
  const ObjectRoomModel model = makeObjectRoomModel(config, prefix);
  for (const auto& [room, weight] : config.label_prior)
    if (!model.findRoomIndex(room))
      throw InputError("config key '" + config::detail::join(prefix, "label_prior." + room) +
                       "': unknown room class '" + room + "' (not in object_room_table)");
}

}  // namespace dsgx::rooms
