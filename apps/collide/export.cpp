// collide --export: the objects as one mesh file, through assimp's exporter.
#include <assimp/Exporter.hpp>
#include <assimp/IOStream.hpp>
#include <assimp/IOSystem.hpp>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>

#include <sys/stat.h>

#include "abcd/error.hpp"
#include "picture.hpp"

namespace collide {

namespace {

// Vertices unshared, so that every face has its own colour: the formats
// assimp writes carry colours per vertex, none per face.
aiMesh* coloured_mesh(const abcd::PictureObject& o, std::size_t index)
{
    auto mesh = std::make_unique<aiMesh>();
    mesh->mName = index == 0 ? "A" : index == 1 ? "B" : "object " + std::to_string(index);
    mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    mesh->mMaterialIndex = 0;
    const auto faces = static_cast<unsigned>(o.mesh.triangles.size());
    mesh->mNumVertices = faces * 3;
    mesh->mVertices = new aiVector3D[mesh->mNumVertices];
    mesh->mColors[0] = new aiColor4D[mesh->mNumVertices];
    mesh->mNumFaces = faces;
    mesh->mFaces = new aiFace[faces];
    for (unsigned t = 0; t < faces; ++t) {
        const glm::vec3 c = o.hit[t] ? o.highlight : o.base;
        aiFace& face = mesh->mFaces[t];
        face.mNumIndices = 3;
        face.mIndices = new unsigned[3];
        for (unsigned k = 0; k < 3; ++k) {
            const glm::dvec4 p = o.pose * glm::dvec4(o.mesh.positions[o.mesh.triangles[t][k]], 1.0);
            const unsigned v = 3 * t + k;
            mesh->mVertices[v] = aiVector3D(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z));
            mesh->mColors[0][v] = aiColor4D(c.r, c.g, c.b, 1.0f);
            face.mIndices[k] = v;
        }
    }
    return mesh.release();
}

// assimp's own files ignore a failed write or close (a full disk): these
// remember the first failure, with the OS's reason, for write_export to
// report.
class CheckedFile : public Assimp::IOStream {
public:
    CheckedFile(std::FILE* file, std::string path, std::string& error)
        : file_(file), path_(std::move(path)), error_(error)
    {}
    ~CheckedFile() override
    {
        if (std::fclose(file_) != 0) fail();
    }
    std::size_t Read(void* buffer, std::size_t size, std::size_t count) override
    {
        return std::fread(buffer, size, count, file_);
    }
    std::size_t Write(const void* buffer, std::size_t size, std::size_t count) override
    {
        const std::size_t written = std::fwrite(buffer, size, count, file_);
        if (written != count) fail();
        return written;
    }
    aiReturn Seek(std::size_t offset, aiOrigin origin) override
    {
        const int whence = origin == aiOrigin_SET ? SEEK_SET : origin == aiOrigin_CUR ? SEEK_CUR : SEEK_END;
        return std::fseek(file_, static_cast<long>(offset), whence) == 0 ? aiReturn_SUCCESS : aiReturn_FAILURE;
    }
    std::size_t Tell() const override { return static_cast<std::size_t>(std::ftell(file_)); }
    std::size_t FileSize() const override
    {
        struct stat info {};
        return fstat(fileno(file_), &info) == 0 ? static_cast<std::size_t>(info.st_size) : 0;
    }
    void Flush() override
    {
        if (std::fflush(file_) != 0) fail();
    }

private:
    void fail()
    {
        if (error_.empty()) error_ = "cannot write '" + path_ + "': " + std::strerror(errno);
    }
    std::FILE* file_;
    std::string path_;
    std::string& error_;
};

class CheckedFiles : public Assimp::IOSystem {
public:
    bool Exists(const char* path) const override { return std::filesystem::exists(path); }
    char getOsSeparator() const override { return '/'; }
    Assimp::IOStream* Open(const char* path, const char* mode) override
    {
        std::FILE* file = std::fopen(path, mode);
        if (!file) {
            if (error.empty()) error = std::string("cannot write '") + path + "': " + std::strerror(errno);
            return nullptr;
        }
        return new CheckedFile(file, path, error);
    }
    void Close(Assimp::IOStream* file) override { delete file; }

    std::string error;  ///< the first failure
};

}  // namespace

void write_export(std::span<const abcd::PictureObject> objects, const std::string& path)
{
    std::string extension = std::filesystem::path(path).extension().string();
    if (!extension.empty()) extension.erase(0, 1);
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    Assimp::Exporter exporter;
    auto* io = new CheckedFiles;  // the exporter owns and deletes it
    exporter.SetIOHandler(io);
    // Several formats share an extension (ply and plyb, stl and stlb): the
    // first listed is the text one.
    std::string format, known;
    for (std::size_t i = 0; i < exporter.GetExportFormatCount(); ++i) {
        const aiExportFormatDesc* d = exporter.GetExportFormatDescription(i);
        if (format.empty() && extension == d->fileExtension) format = d->id;
        if (known.find(std::string(" .") + d->fileExtension + ",") == std::string::npos)
            known += std::string(" .") + d->fileExtension + ",";
    }
    if (format.empty())
        throw abcd::InputError("--export '" + path + "': assimp writes no format of extension '." + extension +
                               "' (it writes" + known.substr(0, known.size() - 1) + ")");
    // assimp's own message for a file it cannot open names no reason.
    if (std::FILE* probe = std::fopen(path.c_str(), "wb"))
        std::fclose(probe);
    else
        throw abcd::InputError("cannot write '" + path + "': " + std::strerror(errno));

    aiScene scene;  // its destructor frees what is built into it here
    scene.mNumMeshes = static_cast<unsigned>(objects.size());
    scene.mMeshes = new aiMesh*[objects.size()];
    for (std::size_t i = 0; i < objects.size(); ++i) scene.mMeshes[i] = coloured_mesh(objects[i], i);
    scene.mNumMaterials = 1;
    scene.mMaterials = new aiMaterial* [1] { new aiMaterial() };
    scene.mRootNode = new aiNode("collide");
    scene.mRootNode->mNumMeshes = scene.mNumMeshes;
    scene.mRootNode->mMeshes = new unsigned[scene.mNumMeshes];
    for (unsigned i = 0; i < scene.mNumMeshes; ++i) scene.mRootNode->mMeshes[i] = i;
    if (exporter.Export(&scene, format, path) != aiReturn_SUCCESS)
        throw abcd::InputError("cannot write '" + path + "': " + exporter.GetErrorString());
    if (!io->error.empty()) throw abcd::InputError(io->error);
}

}  // namespace collide
