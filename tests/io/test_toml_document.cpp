// Editing a TOML document: keys set, replaced and removed; everything else kept.
#include <catch2/catch.hpp>

#include "io/config.hpp"
#include "io/toml_document.hpp"

using namespace aerobpm;

TEST_CASE("a TOML document keeps what is not edited and reads back with the edits", "[toml]") {
  TomlDocument doc = TomlDocument::parse("top = 1\n[a]\nx = 2.5\ny = \"keep\"\n[a.inner]\nu = 1\nv = 2\n[gone]\nz = 1\n",
                                         "doc.toml");
  doc.set("a", "x", 0.1 + 0.2);  // not a short decimal: must read back bit for bit
  doc.set("a", "n", 7L);
  doc.set("b", "flag", true);  // a new table
  doc.set("b", "list", std::vector<long>{1, 2, 3});
  doc.set("", "name", std::string("it's \"quoted\""));
  doc.erase("a", "y");
  doc.erase("a", "absent");
  doc.erase("a.inner", "u");  // a table inside a table
  doc.erase("a.absent", "u");
  doc.erase_table("gone");
  const ConfigTable t = ConfigTable::parse(doc.text(), "edited");
  CHECK(t.integer("top") == 1);
  CHECK(t.table("a").number("x") == 0.1 + 0.2);
  CHECK(t.table("a").integer("n") == 7);
  CHECK(!t.table("a").has("y"));
  CHECK(!t.table("a").table("inner").has("u"));
  CHECK(t.table("a").table("inner").integer("v") == 2);
  CHECK(t.table("b").boolean("flag", false));
  CHECK(t.table("b").numbers("list") == std::vector<double>{1, 2, 3});
  CHECK(t.string("name") == "it's \"quoted\"");
  CHECK(!t.has("gone"));
  CHECK_THROWS_WITH(TomlDocument::parse("[a\n", "bad.toml"), Catch::Contains("bad.toml:1"));
  CHECK_THROWS_WITH(doc.set("top", "x", 1.0), Catch::Contains("not a table"));
}
