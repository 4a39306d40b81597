#include "tactile/geom/contact_csv.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

std::string grid_csv(int rows, int cols) {
  std::string text = "row,col,x,y,z,nx,ny,nz\n";
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      text += std::to_string(r) + "," + std::to_string(c) + "," + std::to_string(20 * c) + "," +
              std::to_string(20 * r) + ",5,0,0,2\n";
    }
  }
  return text;
}

std::string error_of(const std::string& text) {
  try {
    parse_contacts_csv(text, "contacts.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ContactCsv, ParsesAGridAndNormalisesNormals) {
  const ContactGrid grid = parse_contacts_csv(grid_csv(3, 4), "g.csv");
  EXPECT_EQ(grid.rows(), 3);
  EXPECT_EQ(grid.cols(), 4);
  EXPECT_EQ(grid.at(2, 3).position, Eigen::Vector3d(60, 40, 5));
  EXPECT_EQ(grid.at(2, 3).normal, Eigen::Vector3d(0, 0, 1));
}

TEST(ContactCsv, ColumnsInAnyOrderAndOptionalQuaternion) {
  const ContactGrid grid = parse_contacts_csv(
      "nz,ny,nx,z,y,x,col,row,qz,qy,qx,qw\n"
      "1,0,0,1,2,3,0,0,0,0,0,1\n1,0,0,1,2,4,1,0,0,0,0,1\n"
      "1,0,0,1,3,3,0,1,0,0,0,1\n1,0,0,1,3,4,1,1,0,0,0,2\n",
      "g.csv");
  EXPECT_EQ(grid.at(0, 1).position, Eigen::Vector3d(4, 2, 1));
  ASSERT_TRUE(grid.at(1, 1).orientation.has_value());
  EXPECT_DOUBLE_EQ(grid.at(1, 1).orientation->w(), 1.0);
}

TEST(ContactCsv, WriteThenReadIsExact) {
  std::vector<Contact> contacts;
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 3; ++c) {
      Contact contact;
      contact.row = r;
      contact.col = c;
      contact.position = {0.1 * c + 1.0 / 3.0, r * M_PI, std::exp(1.0) * c};
      contact.normal = Eigen::Vector3d(0.1, 0.2 * r, 1).normalized();
      contacts.push_back(contact);
    }
  }
  const ContactGrid grid(2, 3, contacts);
  const ContactGrid back = parse_contacts_csv(contacts_to_csv(grid), "mem");
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(back.contacts()[i].position, grid.contacts()[i].position);
    EXPECT_EQ(back.contacts()[i].normal, grid.contacts()[i].normal);
  }
}

TEST(ContactCsv, BadInputNamesFileLineAndProblem) {
  EXPECT_EQ(error_of(""), "contacts.csv: empty file (expected a header row,col,x,y,z,nx,ny,nz)");
  EXPECT_NE(error_of("row,col,x,y,z,nx,ny\n").find("missing column 'nz'"), std::string::npos);
  EXPECT_NE(error_of("row,col,x,y,z,nx,ny,nz,bogus\n").find("unknown column 'bogus'"),
            std::string::npos);
  std::string nan = grid_csv(2, 2);
  nan.replace(nan.find(",5,0,0,2\n"), 9, ",nan,0,0,2\n");
  EXPECT_NE(error_of(nan).find("line 2: column z: 'nan' is not a finite number"),
            std::string::npos);
  std::string short_line = grid_csv(2, 2);
  short_line.replace(short_line.rfind(",0,0,2\n"), 7, ",0,0\n");
  EXPECT_NE(error_of(short_line).find("line 5: has 7 fields, header has 8"), std::string::npos);
  std::string hole = grid_csv(3, 3);
  hole.erase(hole.find("1,1,"), hole.find('\n', hole.find("1,1,")) - hole.find("1,1,") + 1);
  EXPECT_NE(error_of(hole).find("has a hole: no contact (1, 1)"), std::string::npos);
  EXPECT_NE(error_of(grid_csv(1, 5)).find("at least 2 x 2"), std::string::npos);
  std::string duplicate = grid_csv(2, 2) + "1,1,0,0,0,0,0,1\n";
  EXPECT_NE(error_of(duplicate).find("contact (1, 1) appears twice"), std::string::npos);
  std::string zero = grid_csv(2, 2);
  zero.replace(zero.find(",5,0,0,2\n"), 9, ",5,0,0,0\n");
  EXPECT_NE(error_of(zero).find("zero length"), std::string::npos);
  EXPECT_NE(error_of("row,col,x,y,z,nx,ny,nz\n-1,0,0,0,0,0,0,1\n").find("not a grid index"),
            std::string::npos);
}

TEST(ContactCsv, MissingFileIsAnInputError) {
  try {
    read_contacts_csv("/nonexistent/contacts.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/contacts.csv: cannot open contacts file");
  }
}

TEST(ContactCsv, WriteIsAtomicAndLeavesNoTemporaryFile) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "tactile_csv_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "grid.csv").string();
  write_contacts_csv(path, parse_contacts_csv(grid_csv(2, 2), "mem"));
  EXPECT_EQ(read_contacts_csv(path).rows(), 2);
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    files += entry.is_regular_file();
  EXPECT_EQ(files, 1);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tactile::geom
