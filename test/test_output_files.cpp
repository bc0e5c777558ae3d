// Output_files: regular files replaced together; links written through; devices and FIFOs
// written in place, never replaced.
#include "test_common.h"

#include "gearquad/error.h"
#include "gearquad/writers.h"

#include <fstream>
#include <sstream>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <thread>

using namespace gearquad;


TEST_CASE("output files: a symbolic link is written through, not replaced", "[outputs]") {
  namespace fs = std::filesystem;
  const fs::path dir = gq_test::temp_dir("outputs_link");
  fs::create_directories(dir / "real");
  std::ofstream(dir / "real" / "mesh.vtu") << "old";
  fs::create_symlink("real/mesh.vtu", dir / "link.vtu");
  write_file_atomic((dir / "link.vtu").string(), "new content");
  CHECK(fs::is_symlink(dir / "link.vtu"));
  CHECK(gq_test::file_contents((dir / "real" / "mesh.vtu").string()) == "new content");
  // A dangling link: the file it names is created.
  fs::create_symlink("real/made.csv", dir / "dangling.csv");
  write_file_atomic((dir / "dangling.csv").string(), "x");
  CHECK(fs::is_symlink(dir / "dangling.csv"));
  CHECK(gq_test::file_contents((dir / "real" / "made.csv").string()) == "x");
  for (const auto& e : fs::directory_iterator(dir / "real")) CHECK(e.path().string().find(".tmp") == std::string::npos);
}

TEST_CASE("output files: a FIFO and a device are written in place, not replaced", "[outputs]") {
  namespace fs = std::filesystem;
  const fs::path dir = gq_test::temp_dir("outputs_fifo");
  const std::string fifo = (dir / "pipe").string();
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  std::string got;
  std::thread reader([&] { got = gq_test::file_contents(fifo); });
  {
    // Two files of one command: the regular one moved into place, then the FIFO written; a
    // patch of bytes already written reaches the FIFO too.
    Output_files out;
    out.open((dir / "a.txt").string()).write("regular");
    Sink& s = out.open(fifo);
    s.write(std::string(3u << 20, 'x'));
    s.patch(0, "HEAD", 4);
    out.commit();
  }
  reader.join();
  CHECK(fs::is_fifo(fifo));
  REQUIRE(got.size() == (3u << 20));
  CHECK(got.compare(0, 5, "HEADx") == 0);
  CHECK(gq_test::file_contents((dir / "a.txt").string()) == "regular");
  // /dev/null stays the device.
  write_file_atomic("/dev/null", "nothing");
  struct stat st{};
  REQUIRE(::stat("/dev/null", &st) == 0);
  CHECK(S_ISCHR(st.st_mode));
  CHECK(!fs::exists("/dev/null.tmp" + std::to_string(::getpid())));
}

TEST_CASE("output files: /dev/fd/N is written through the descriptor, at its offset", "[outputs]") {
  // What `--elements /dev/stdout > file` needs: the bytes go after what was written there
  // already (the descriptor's offset), and the file is neither replaced nor truncated.
  namespace fs = std::filesystem;
  const fs::path dir = gq_test::temp_dir("outputs_fd");
  const std::string file = (dir / "out.txt").string();
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  REQUIRE(fd >= 0);
  REQUIRE(::write(fd, "before|", 7) == 7);
  struct stat before{};
  REQUIRE(::stat(file.c_str(), &before) == 0);
  write_file_atomic("/dev/fd/" + std::to_string(fd), "csv|");
  REQUIRE(::write(fd, "after", 5) == 5);
  ::close(fd);
  CHECK(gq_test::file_contents(file) == "before|csv|after");
  struct stat now{};
  REQUIRE(::stat(file.c_str(), &now) == 0);
  CHECK(now.st_ino == before.st_ino);
}
