#pragma once
// KITTI's object types (the devkit's readme: Car, Van, Truck, Pedestrian, Person_sitting,
// Cyclist, Tram, Misc, DontCare), lidarbench's classes and the bench's actor kinds, in one
// table (kitti_classes.cpp): what the dataset export writes, replay and offline evaluation read.
#include <lb/core/types.hpp>
#include <optional>
#include <string>

namespace lb {

// The class of a KITTI type: Car -> small motor; Van, Truck, Tram -> big motor; Cyclist ->
// non-motor; Pedestrian, Person_sitting -> pedestrian; Misc -> unknown. Any other type
// (DontCare, a typo): std::nullopt.
std::optional<ObjectClass> object_class_of_kitti_type(const std::string& type);

// The KITTI type written for a class: Car, Van, Cyclist, Pedestrian; unknown -> Misc.
const char* kitti_type_of(ObjectClass c);

// An actor kind's (van, car, quadricycle, truck, motorbike, pedestrian) KITTI type and class.
// std::invalid_argument naming the kind for any other.
const char* kitti_type_of_kind(const std::string& kind);
ObjectClass object_class_of_kind(const std::string& kind);

// ObjectClass from a lidarbench class name (small_motor ...; lb::to_string) or a KITTI type.
std::optional<ObjectClass> object_class_from_string(const std::string& s);

}  // namespace lb
