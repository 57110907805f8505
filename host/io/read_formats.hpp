// read_formats.hpp (internal): the image formats clshade reads (model textures and
// read_image), each known by its content and by its name. A file is read only when both
// say the same format, and then only by that format's OpenImageIO reader, from bytes in
// memory: OpenImageIO's other readers (a movie's, which follows a playlist to other
// files; the "null" reader, which invents an image from its name; ...) are never used,
// and no reader can open a file of its own.
#pragma once

#include <string>
#include <string_view>

namespace clshade {

struct ReadFormat {
    const char* label;       // "PNG", for messages
    const char* reader;      // OpenImageIO's name of its reader ("png", "jpeg", "openexr", ...)
    const char* extensions;  // the names it goes by: ".jpg .jpeg"
};

// The format whose signature `bytes` (a file's first bytes, at least 18 of them for a
// TGA) begin with, or null.
const ReadFormat* format_of_content(std::string_view bytes);

// The format a name's extension (any case) says, or null.
const ReadFormat* format_of_name(const std::string& name);

// The format of the file `name` holding `bytes`: its content's, which its extension must
// name too; null, with `why` set (naming what each says), otherwise. With
// `content_only` (an image embedded in a model, whose name is made up) the content decides.
const ReadFormat* readable_format(const std::string& name, std::string_view bytes, bool content_only, std::string& why);

// The width and height the header of a `format` file declares, read where the format
// puts them (PNG, GIF, BMP, TGA, DDS at fixed places; JPEG in its first frame header),
// before any reader sees the file (some allocate by it as they open: GIF's reader its
// whole canvas); false for the other formats and for a header cut short.
bool declared_size(const ReadFormat& format, std::string_view bytes, uint64_t& width, uint64_t& height);

// Whether a `format` file's header is one its reader can be trusted with; false, with
// `why` set, for the headers that send OpenImageIO 2.4's readers astray: an EXR
// attribute declaring more bytes than the file holds (OpenEXR allocates by it before it
// can know the file is shorter: a 122-byte file took 2 GB); a DDS pixel format that
// divides by zero (DXT2, DXT4) or reads a channel through an empty bit mask (a loop that
// never ends). A header cut short is the reader's to report.
bool header_readable(const ReadFormat& format, std::string_view bytes, std::string& why);

// "PNG (.png), JPEG (.jpg .jpeg), ...".
std::string read_formats();

}  // namespace clshade
