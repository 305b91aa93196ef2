// What stands between a mesh file and assimp: the formats assimp alone reads are checked by
// content first, and assimp is only allowed the importers that claim the file's extension.
#pragma once
#include <string>

namespace Assimp {
class Importer;
}

namespace tw {

// Throws TW_ERR_PARSE naming path unless it is a valid glTF 2 file: for .glb the binary header
// (magic "glTF", version 2, length = file size) and chunk layout (a JSON chunk first, at most one
// BIN chunk right after it, every chunk 4-byte aligned and inside the file); for both .glb and
// .gltf a JSON object with asset.version "2.x" whose buffers are data URIs, the GLB's BIN chunk
// or regular files beside it no shorter than their byteLength, every buffer view inside its
// buffer and every accessor (1..2^31 elements) inside its buffer view. Other extensions pass.
void check_gltf(const std::string& path, const std::string& lower_extension);

// Throws TW_ERR_PARSE naming path when a .dae has a control character (XML has none but tab and
// line ends) or a character other than digits and spaces in an index list (<p>, <vcount>, <v>,
// <h>), on which assimp's COLLADA reader appends indices until memory runs out. Others pass.
void check_collada(const std::string& path, const std::string& lower_extension);

// Unregisters (and frees) every importer of importer that does not claim path's extension,
// so that assimp never falls back to guessing the format by content (which sent a .glb, .gltf,
// .xml or unknown extension holding PLY text into assimp's PLY reader, which hangs on it).
// Throws TW_ERR_PARSE naming path when no importer claims the extension.
void keep_only_importers_of_extension(Assimp::Importer& importer, const std::string& path);

}  // namespace tw
