// The formats library: CSV lines, XML and HTML escaping, KITTI's types; and core's whole-file
// reader that every loader uses.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/core/read_file.hpp>
#include <lb/formats/csv.hpp>
#include <lb/formats/escape.hpp>
#include <lb/formats/kitti_classes.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using Fields = std::vector<std::string>;
using lb::ObjectClass;

TEST(Csv, SplitsQuotedFieldsAndDropsCarriageReturns) {
  EXPECT_EQ(lb::split_csv_line("a,b,c"), (Fields{"a", "b", "c"}));
  EXPECT_EQ(lb::split_csv_line(""), (Fields{""}));
  EXPECT_EQ(lb::split_csv_line("a,"), (Fields{"a", ""}));
  EXPECT_EQ(lb::split_csv_line(",,"), (Fields{"", "", ""}));
  EXPECT_EQ(lb::split_csv_line("1,\"van, white\",2\r"), (Fields{"1", "van, white", "2"}));
  EXPECT_EQ(lb::split_csv_line("\"say \"\"hi\"\"\",x"), (Fields{"say \"hi\"", "x"}));
  // An unclosed quote runs to the end of the line (no crash, no lost bytes).
  EXPECT_EQ(lb::split_csv_line("a,\"b,c"), (Fields{"a", "b,c"}));
}

TEST(Csv, FieldsQuotedOnlyWhenNeededAndReadBack) {
  EXPECT_EQ(lb::csv_field("van"), "van");
  EXPECT_EQ(lb::csv_field(""), "");
  EXPECT_EQ(lb::csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(lb::csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  const Fields names = {"plain", "with, comma", "with \"quotes\"", "two\nlines", ""};
  std::string line;
  for (const std::string& n : names) line += (line.empty() ? "" : ",") + lb::csv_field(n);
  EXPECT_EQ(lb::split_csv_line(line), names);
}

TEST(Csv, SplitFieldsInterpretsNothing) {
  EXPECT_EQ(lb::split_fields("GPGGA,1,\"2\",\r", ','), (Fields{"GPGGA", "1", "\"2\"", "\r"}));
  EXPECT_EQ(lb::split_fields("", ','), (Fields{""}));
  EXPECT_EQ(lb::split_fields("a b", ' '), (Fields{"a", "b"}));
}

TEST(Escape, XmlKeepsAttributeWhitespaceAndDropsControlCharacters) {
  EXPECT_EQ(lb::xml_escape("a<b>&\"c'\n\x01"), "a&lt;b&gt;&amp;&quot;c&apos;&#10;?");
  EXPECT_EQ(lb::xml_escape("\r\t"), "&#13;&#9;");
  EXPECT_EQ(lb::xml_escape(""), "");
}

TEST(Escape, HtmlEscapesMarkupOnly) {
  EXPECT_EQ(lb::html_escape("<a href=\"x\">&</a>"), "&lt;a href=&quot;x&quot;&gt;&amp;&lt;/a&gt;");
  EXPECT_EQ(lb::html_escape("it's\n\x01"), "it&#39;s\n\x01");
  EXPECT_EQ(lb::html_escape(""), "");
}

TEST(KittiClasses, TypesClassesAndKindsFromOneTable) {
  EXPECT_EQ(lb::object_class_of_kitti_type("Car"), ObjectClass::kSmallMotor);
  for (const char* t : {"Van", "Truck", "Tram"})
    EXPECT_EQ(lb::object_class_of_kitti_type(t), ObjectClass::kBigMotor) << t;
  EXPECT_EQ(lb::object_class_of_kitti_type("Cyclist"), ObjectClass::kNonMotor);
  EXPECT_EQ(lb::object_class_of_kitti_type("Pedestrian"), ObjectClass::kPedestrian);
  EXPECT_EQ(lb::object_class_of_kitti_type("Person_sitting"), ObjectClass::kPedestrian);
  EXPECT_EQ(lb::object_class_of_kitti_type("Misc"), ObjectClass::kUnknown);
  EXPECT_FALSE(lb::object_class_of_kitti_type("DontCare").has_value());
  EXPECT_FALSE(lb::object_class_of_kitti_type("car").has_value());  // KITTI's types are cased
  EXPECT_STREQ(lb::kitti_type_of(ObjectClass::kSmallMotor), "Car");
  EXPECT_STREQ(lb::kitti_type_of(ObjectClass::kBigMotor), "Van");
  EXPECT_STREQ(lb::kitti_type_of(ObjectClass::kNonMotor), "Cyclist");
  EXPECT_STREQ(lb::kitti_type_of(ObjectClass::kPedestrian), "Pedestrian");
  EXPECT_STREQ(lb::kitti_type_of(ObjectClass::kUnknown), "Misc");
  // Every class's written type reads back as that class.
  for (ObjectClass c : {ObjectClass::kUnknown, ObjectClass::kSmallMotor, ObjectClass::kBigMotor,
                        ObjectClass::kNonMotor, ObjectClass::kPedestrian})
    EXPECT_EQ(lb::object_class_of_kitti_type(lb::kitti_type_of(c)), c);
  EXPECT_STREQ(lb::kitti_type_of_kind("van"), "Van");
  EXPECT_STREQ(lb::kitti_type_of_kind("truck"), "Truck");
  EXPECT_STREQ(lb::kitti_type_of_kind("quadricycle"), "Car");
  EXPECT_STREQ(lb::kitti_type_of_kind("motorbike"), "Cyclist");
  EXPECT_EQ(lb::object_class_of_kind("truck"), ObjectClass::kBigMotor);
  EXPECT_EQ(lb::object_class_of_kind("car"), ObjectClass::kSmallMotor);
  EXPECT_EQ(lb::object_class_of_kind("pedestrian"), ObjectClass::kPedestrian);
  EXPECT_THROW(lb::object_class_of_kind("tram"), std::invalid_argument);
  EXPECT_THROW(lb::kitti_type_of_kind(""), std::invalid_argument);
}

TEST(ReadFile, WholeBytesOrANamedError) {
  const fs::path dir = fs::temp_directory_path() / "lb_formats_test";
  fs::create_directories(dir);
  const std::string bytes("a\0b\r\n\xff", 6);
  std::ofstream(dir / "f.bin", std::ios::binary) << bytes;
  EXPECT_EQ(lb::read_file(dir / "f.bin"), bytes);
  EXPECT_EQ(lb::read_file_if_present(dir / "f.bin"), bytes);
  std::ofstream(dir / "empty.txt");
  EXPECT_EQ(lb::read_file(dir / "empty.txt"), "");
  EXPECT_FALSE(lb::read_file_if_present(dir / "missing").has_value());
  try {
    lb::read_file(dir / "missing", "cannot read the detections file");
    ADD_FAILURE() << "no error for a missing file";
  } catch (const lb::ConfigError& e) {
    EXPECT_EQ(e.file(), (dir / "missing").string());
    EXPECT_NE(std::string(e.what()).find("cannot read the detections file"), std::string::npos);
  }
  fs::remove_all(dir);
}

}  // namespace
