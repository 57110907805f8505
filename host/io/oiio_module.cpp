// oiio_module.cpp: libclshade_oiio.so, the only file that includes OpenImageIO
// (oiio_module.hpp says why it is a module of its own). Images are encoded into memory
// (OpenImageIO's IOProxy), so an encoder never meets a disk error (libjpeg would end
// the process on one).
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <memory>
#include <set>
#include <string>

#include "io/oiio_module.hpp"

namespace clshade {

namespace {

// OpenImageIO's memory reader with every read held inside the buffer: its own (2.4) takes
// a negative offset, which a hostile file's seek can ask for, as it is and copies from
// before the buffer (found by the texture fuzzer: an EXR's line offset).
class BoundedMemReader final : public OIIO::Filesystem::IOMemReader {
  public:
    using IOMemReader::IOMemReader;
    size_t read(void* buf, size_t size) override {
        const size_t n = pread(buf, size, m_pos);
        m_pos += int64_t(n);
        return n;
    }
    size_t pread(void* buf, size_t size, int64_t offset) override {
        if (offset < 0 || uint64_t(offset) >= m_buf.size()) return 0;
        size = size_t(std::min<uint64_t>(size, m_buf.size() - uint64_t(offset)));
        std::memcpy(buf, m_buf.data() + offset, size);
        return size;
    }
};

}  // namespace

struct OiioReader {
    std::unique_ptr<BoundedMemReader> memory;
    std::unique_ptr<OIIO::ImageInput> in;
};

namespace {

std::string error_or(std::string why, const char* otherwise) { return why.empty() ? otherwise : why; }

bool encode(const std::string& format, const std::string& name, int width, int height, int channels, int stride,
            bool is_float, const void* data, std::vector<unsigned char>& out, std::string& why) {
    auto writer = OIIO::ImageOutput::create(format);
    if (!writer) {
        why = error_or(OIIO::geterror(), "no writer for this format");
        return false;
    }
    OIIO::Filesystem::IOVecOutput memory(out);
    writer->set_ioproxy(&memory);
    OIIO::ImageSpec spec(width, height, channels, is_float ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
    // An empty DateTime: OpenImageIO stamps TIFF and EXR files with the time of writing
    // otherwise, and the same image must give the same bytes.
    spec.attribute("DateTime", "");
    // The channels as given: OpenImageIO would otherwise take colour as premultiplied by
    // alpha and divide it out for the formats that store straight alpha (PNG, TIFF, TGA).
    spec.attribute("oiio:UnassociatedAlpha", 1);
    const OIIO::TypeDesc type = is_float ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8;
    const OIIO::stride_t xstride = OIIO::stride_t(stride) * OIIO::stride_t(type.size());
    bool ok = writer->open(name, spec) && writer->write_image(type, data, xstride);
    ok = writer->close() && ok;
    if (!ok || out.empty()) {
        why = error_or(writer->geterror(), "the writer failed");
        return false;
    }
    return true;
}

OiioReader* open(const std::string& name, const void* bytes, size_t size, const std::string& format, std::string& why) {
    auto r = std::make_unique<OiioReader>();
    // The channels as stored: OpenImageIO would otherwise premultiply colour by alpha in
    // formats that store straight alpha (PNG, TGA); OpenGL's glTexImage2D takes them as
    // stored, and read_image must give back what write_image wrote.
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    // The format's own reader, given the bytes before it opens (OpenImageIO 2.4's
    // ImageInput::open(name, config, proxy) and create(name) look for the file by name,
    // and would pick a reader by it).
    r->memory = std::make_unique<BoundedMemReader>(bytes, size);
    r->in = OIIO::ImageInput::create(format);
    if (r->in && r->in->format_name() != format) {
        why = "OpenImageIO has no " + format + " reader";
        return nullptr;
    }
    OIIO::ImageSpec opened;
    if (r->in && !(r->in->set_ioproxy(r->memory.get()) && r->in->open(name, opened, config))) {
        why = r->in->geterror();
        r->in.reset();
    }
    if (!r->in) {
        if (why.empty()) why = error_or(OIIO::geterror(), "not an image OpenImageIO reads");
        return nullptr;
    }
    r->in->threads(1);
    return r.release();
}

void spec(const OiioReader* r, int& width, int& height, int& channels, int& depth, bool& is_8bit) {
    const OIIO::ImageSpec& s = r->in->spec();
    width = s.width, height = s.height, channels = s.nchannels, depth = s.depth;
    is_8bit = s.format == OIIO::TypeDesc::UINT8 && s.channelformats.empty();
}

OIIO::TypeDesc type(bool as_8bit) { return as_8bit ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT; }

bool read_image(OiioReader* r, int channels, bool as_8bit, void* data, std::string& why) {
    if (r->in->read_image(0, 0, 0, channels, type(as_8bit), data)) return true;
    why = error_or(r->in->geterror(), "cannot decode it");
    return false;
}

bool read_scanline(OiioReader* r, int y, bool as_8bit, void* row, std::string& why) {
    if (r->in->read_scanline(y, 0, type(as_8bit), row)) return true;
    why = error_or(r->in->geterror(), "cannot decode it");
    return false;
}

void close(OiioReader* r) { delete r; }

const OiioModule kModule{kOiioModuleAbi, encode, open, spec, read_image, read_scanline, close};

}  // namespace
}  // namespace clshade

namespace clshade {
namespace {

// The ids of this process's threads (/proc/self/task).
std::set<std::string> thread_ids() {
    std::set<std::string> ids;
    std::error_code ec;
    for (std::filesystem::directory_iterator it("/proc/self/task", ec), end; !ec && it != end; it.increment(ec))
        ids.insert(it->path().filename().string());
    return ids;
}

}  // namespace
}  // namespace clshade

extern "C" __attribute__((visibility("default"))) const clshade::OiioModule* clshade_oiio_module() {
    // No thread pools, OpenImageIO's or OpenEXR's: textures are decoded in forked
    // children (texture_child.cpp), where a pool's threads would be missing and a read
    // waiting on them would hang. OpenImageIO's pool starts a worker as it is made and
    // this stops it at once; the worker takes the pool's spin lock as it starts, and a
    // child forked before it let go would spin on that lock for ever (the DDS reader's
    // parallel_for asks the pool who is a worker: half of the children that read a DXT1
    // hung). So the threads started here are waited for until they have ended (at most
    // 2 s: a thread the caller starts meanwhile is waited for too).
    static const bool single_threaded = [] {
        const std::set<std::string> before = clshade::thread_ids();
        OIIO::attribute("threads", 1);
        OIIO::attribute("exr_threads", -1);
        auto started_ended = [&] {
            for (const std::string& id : clshade::thread_ids())
                if (!before.count(id)) return false;
            return true;
        };
        for (int wait = 0; wait < 2000 && !started_ended(); ++wait) usleep(1000);
        return true;
    }();
    (void)single_threaded;
    return &clshade::kModule;
}
