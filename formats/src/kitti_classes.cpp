#include <lb/formats/kitti_classes.hpp>
#include <stdexcept>

namespace lb {
namespace {

struct KittiType {
  const char* type;
  ObjectClass cls;
  const char* kinds[2];  // the actor kinds written as this type (null: none)
};

// The first row of a class is the type written for it.
constexpr KittiType kTypes[] = {
    {"Car", ObjectClass::kSmallMotor, {"car", "quadricycle"}},
    {"Van", ObjectClass::kBigMotor, {"van", nullptr}},
    {"Truck", ObjectClass::kBigMotor, {"truck", nullptr}},
    {"Tram", ObjectClass::kBigMotor, {nullptr, nullptr}},
    {"Cyclist", ObjectClass::kNonMotor, {"motorbike", nullptr}},
    {"Pedestrian", ObjectClass::kPedestrian, {"pedestrian", nullptr}},
    {"Person_sitting", ObjectClass::kPedestrian, {nullptr, nullptr}},
    {"Misc", ObjectClass::kUnknown, {nullptr, nullptr}},
};

const KittiType& row_of_kind(const std::string& kind) {
  for (const KittiType& t : kTypes)
    for (const char* k : t.kinds)
      if (k && kind == k) return t;
  throw std::invalid_argument("unknown actor kind '" + kind + "'");
}

}  // namespace

std::optional<ObjectClass> object_class_of_kitti_type(const std::string& type) {
  for (const KittiType& t : kTypes)
    if (type == t.type) return t.cls;
  return std::nullopt;
}

const char* kitti_type_of(ObjectClass c) {
  for (const KittiType& t : kTypes)
    if (t.cls == c) return t.type;
  return "Misc";
}

const char* kitti_type_of_kind(const std::string& kind) { return row_of_kind(kind).type; }

ObjectClass object_class_of_kind(const std::string& kind) { return row_of_kind(kind).cls; }

std::optional<ObjectClass> object_class_from_string(const std::string& s) {
  for (ObjectClass c : {ObjectClass::kUnknown, ObjectClass::kSmallMotor, ObjectClass::kBigMotor,
                        ObjectClass::kNonMotor, ObjectClass::kPedestrian})
    if (s == to_string(c)) return c;
  return object_class_of_kitti_type(s);
}

}  // namespace lb
