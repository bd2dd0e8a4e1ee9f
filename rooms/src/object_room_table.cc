// dsgx's default P(object class | room class) table.
//
// Provenance: written for dsgx from common knowledge of how rooms are furnished, not taken
// from any published table. Weights are on a 0-10 "how typical is one such object among the
// objects of this room" scale: 8-10 for the objects that define the room (a bed in a
// bedroom), 4-7 for frequent companions, 1-3 for objects that occur but say little. Rows are
// normalised by ObjectRoomModel, and every unlisted class keeps a small floor probability, so
// one odd object lowers a room class without ruling it out. The room classes are the labels
// the ground truth uses: Sweet Home 3D room names (mesh/src/sh3d_ground_truth.cc: toilet,
// bathroom, laundry, kitchen, dining_room, living_room, bedroom, office, corridor, hall,
// storage, garage, balcony, terrace) and the office generator's (meeting_room, open_office).
#include "dsgx/rooms/object_room_model.h"

namespace dsgx::rooms {

ObjectRoomModel::Table ObjectRoomModel::defaultTable() {
  return {
      {"balcony", {{"plant", 8}, {"chair", 3}, {"table", 2}, {"bench", 2}, {"decoration", 1}}},
      {"bathroom",
       {{"toilet", 7}, {"sink", 7}, {"bathtub", 5}, {"shower", 5}, {"mirror", 5},
        {"cabinet", 3}, {"shelf", 2}, {"trash_can", 2}, {"washing_machine", 1},
        {"radiator", 1}}},
      {"bedroom",
       {{"bed", 8}, {"nightstand", 6}, {"wardrobe", 6}, {"dresser", 5}, {"pillow", 5},
        {"lamp", 4}, {"curtain", 3}, {"mirror", 2}, {"chair", 2}, {"desk", 2}, {"rug", 2},
        {"cabinet", 2}, {"shelf", 1}, {"tv", 1}, {"plant", 1}, {"decoration", 1}}},
      {"corridor",
       {{"fire_extinguisher", 4}, {"plant", 3}, {"radiator", 2}, {"trash_can", 2},
        {"bench", 2}, {"decoration", 2}, {"cabinet", 1}, {"lamp", 1}, {"mirror", 1},
        {"box", 1}, {"rug", 1}, {"shelf", 1}}},
      {"dining_room",
       {{"table", 8}, {"chair", 9}, {"cabinet", 3}, {"lamp", 3}, {"plant", 2},
        {"decoration", 2}, {"rug", 2}, {"curtain", 2}, {"shelf", 1}}},
      {"garage",
       {{"box", 4}, {"shelf", 4}, {"bucket", 3}, {"pallet", 2}, {"cabinet", 2},
        {"trash_can", 2}, {"pallet_jack", 1}, {"appliance", 1}}},
      {"hall",
       {{"mirror", 3}, {"cabinet", 3}, {"bench", 3}, {"shelf", 2}, {"plant", 2}, {"lamp", 2},
        {"rug", 2}, {"decoration", 2}, {"wardrobe", 2}, {"stool", 1}}},
      {"kitchen",
       {{"counter", 8}, {"refrigerator", 6}, {"cabinet", 6}, {"oven", 5}, {"stove", 5},
        {"microwave", 5}, {"sink", 5}, {"dishwasher", 4}, {"appliance", 4}, {"chair", 4},
        {"table", 3}, {"trash_can", 3}, {"stool", 2}, {"shelf", 2}, {"washing_machine", 1},
        {"lamp", 1}, {"plant", 1}, {"box", 1}}},
      {"laundry",
       {{"washing_machine", 8}, {"sink", 3}, {"cabinet", 3}, {"shelf", 3}, {"bucket", 3},
        {"box", 2}, {"appliance", 2}, {"trash_can", 1}}},
      {"living_room",
       {{"sofa", 8}, {"tv", 6}, {"table", 5}, {"lamp", 5}, {"rug", 4}, {"plant", 4},
        {"bookshelf", 4}, {"pillow", 4}, {"curtain", 4}, {"decoration", 4}, {"chair", 3},
        {"shelf", 3}, {"cabinet", 3}, {"fireplace", 2}, {"piano", 1}, {"radiator", 1}}},
      {"meeting_room",
       {{"chair", 10}, {"table", 8}, {"tv", 3}, {"monitor", 2}, {"plant", 2}, {"cabinet", 1},
        {"trash_can", 1}}},
      {"office",
       {{"desk", 8}, {"chair", 8}, {"monitor", 7}, {"computer", 6}, {"cabinet", 4},
        {"bookshelf", 3}, {"shelf", 3}, {"lamp", 2}, {"plant", 2}, {"trash_can", 2},
        {"box", 1}}},
      {"open_office",
       {{"desk", 9}, {"chair", 9}, {"monitor", 8}, {"computer", 7}, {"cabinet", 3},
        {"plant", 3}, {"trash_can", 2}, {"shelf", 2}, {"table", 1}}},
      {"storage",
       {{"shelf", 8}, {"box", 8}, {"cabinet", 5}, {"bucket", 2}, {"pallet", 2},
        {"wardrobe", 2}, {"appliance", 1}, {"trash_can", 1}}},
      {"terrace", {{"plant", 7}, {"chair", 4}, {"table", 4}, {"bench", 2}, {"decoration", 1}}},
      {"toilet", {{"toilet", 9}, {"sink", 5}, {"mirror", 2}, {"trash_can", 2}, {"shelf", 1}}},
  };
}

}  // namespace dsgx::rooms
