// Materials and media: glTF's metallic-roughness base colour (textures averaged), KHR_materials_transmission,
// _volume, _ior and the draft _volume_scatter, and SNELL_medium, read into an opaque surface, a thin pane
// (transmission without a volume) or a medium boundary.
#include "scene/gltf_convert.h"
#include "scene/volume_scatter.h"

#include <algorithm>
#include <cmath>

namespace snell::gltf_detail {

namespace {

glm::vec3 texture_mean(Context& ctx, const tinygltf::Model& m, int texture, const std::string& who) {
    if (texture < 0 || size_t(texture) >= m.textures.size())
        ctx.error(who, "texture " + std::to_string(texture) + " does not exist");
    int source = m.textures[size_t(texture)].source;
    if (source == -1) return glm::vec3(1.0f);  // no image (an extension may supply one): white
    if (source < 0 || size_t(source) >= m.images.size())
        ctx.error(idx("textures", size_t(texture)), "image source " + std::to_string(source) + " does not exist");
    const tinygltf::Image& img = m.images[size_t(source)];
    if (img.image.empty() || img.component != 4 || img.bits != 8) {
        ctx.warn_once("undecoded:" + std::to_string(source),
                      idx("images", size_t(source)) +
                          " is not a PNG snell decodes: its material uses baseColorFactor alone");
        return glm::vec3(1.0f);
    }
    glm::dvec3 sum(0.0);
    size_t n = size_t(img.width) * size_t(img.height);
    if (img.image.size() < 4 * n) return glm::vec3(1.0f);
    auto to_linear = [](double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); };
    for (size_t i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) sum[k] += to_linear(img.image[4 * i + size_t(k)] / 255.0);
    return glm::vec3(sum / double(std::max<size_t>(n, 1)));
}

/// The base colour factor, checked, and every texture reference of the material.
glm::vec3 base_color(Context& ctx, const tinygltf::Model& m, const tinygltf::Material& mat, const std::string& who) {
    // Every texture reference must resolve, even those snell does not use.
    for (int t :
         {mat.pbrMetallicRoughness.baseColorTexture.index, mat.pbrMetallicRoughness.metallicRoughnessTexture.index,
          mat.normalTexture.index, mat.occlusionTexture.index, mat.emissiveTexture.index})
        if (t >= 0 && size_t(t) >= m.textures.size())
            ctx.error(who, "texture " + std::to_string(t) + " does not exist");

    const auto& bcf = mat.pbrMetallicRoughness.baseColorFactor;
    glm::vec3 albedo(1.0f);
    if (!bcf.empty()) {
        if (bcf.size() != 4) ctx.error(who, "baseColorFactor must have 4 components");
        for (int k = 0; k < 3; ++k) {
            if (!std::isfinite(bcf[size_t(k)]) || bcf[size_t(k)] < 0 || bcf[size_t(k)] > 1)
                ctx.error(who, "baseColorFactor must lie in [0, 1]");
            albedo[k] = float(bcf[size_t(k)]);
        }
    }
    return albedo;
}

/// The values of the material extensions snell reads, each checked; the extension objects themselves where the
/// medium needs them later.
struct MaterialExtensions {
    double transmission, thickness, ior;
    const tinygltf::Value* med;      ///< SNELL_medium, or null
    const tinygltf::Value* scatter;  ///< KHR_materials_volume_scatter, or null
    std::optional<glm::dvec3> attenuation_color;
    std::optional<double> attenuation_distance;
    glm::dvec3 multiscatter;
    double anisotropy;
};

MaterialExtensions read_extensions(Context& ctx, const tinygltf::Material& mat, const std::string& who) {
    double transmission = 0, thickness = 0, ior = 1.5;
    const tinygltf::Value* tr = ext_object(mat.extensions, "KHR_materials_transmission");
    const tinygltf::Value* vol = ext_object(mat.extensions, "KHR_materials_volume");
    const tinygltf::Value* ior_ext = ext_object(mat.extensions, "KHR_materials_ior");
    const tinygltf::Value* med = ext_object(mat.extensions, "SNELL_medium");
    const tinygltf::Value* scatter = ext_object(mat.extensions, "KHR_materials_volume_scatter");
    for (auto [ptr, name] : {std::pair{tr, "KHR_materials_transmission"}, std::pair{vol, "KHR_materials_volume"},
                             std::pair{ior_ext, "KHR_materials_ior"}, std::pair{med, "SNELL_medium"},
                             std::pair{scatter, "KHR_materials_volume_scatter"}})
        if (ptr && !ptr->IsObject()) ctx.error(who, std::string(name) + " is not an object");
    if (tr) {
        transmission = number_field(ctx, *tr, "transmissionFactor", who + " KHR_materials_transmission").value_or(0.0);
        if (transmission < 0 || transmission > 1) ctx.error(who, "transmissionFactor must lie in [0, 1]");
    }
    if (vol) {
        thickness = number_field(ctx, *vol, "thicknessFactor", who + " KHR_materials_volume").value_or(0.0);
        if (thickness < 0) ctx.error(who, "thicknessFactor must be >= 0");
    }
    if (ior_ext) ior = number_field(ctx, *ior_ext, "ior", who + " KHR_materials_ior").value_or(1.5);
    if (ior != 0.0 && ior < 1.0) ctx.error(who, "KHR_materials_ior ior " + std::to_string(ior) + " must be 0 or >= 1");
    std::optional<glm::dvec3> attenuation_color;
    std::optional<double> attenuation_distance;
    if (vol) {
        attenuation_color = vec3_field(ctx, *vol, "attenuationColor", who + " KHR_materials_volume");
        attenuation_distance = number_field(ctx, *vol, "attenuationDistance", who + " KHR_materials_volume");
        if (attenuation_color && (glm::any(glm::lessThan(*attenuation_color, glm::dvec3(0.0))) ||
                                  glm::any(glm::greaterThan(*attenuation_color, glm::dvec3(1.0)))))
            ctx.error(who, "attenuationColor must lie in [0, 1]");
        if (attenuation_distance && !(*attenuation_distance > 0)) ctx.error(who, "attenuationDistance must be > 0");
    }
    // The Khronos draft's scattering (volume_scatter.h). Its multi-scatter albedo was `multiscatterColor` in the draft
    // of PR #2453 and is `multiscatterColorFactor` at the PR's head: both are read, one at a time.
    glm::dvec3 multiscatter(0.0);
    double anisotropy = 0.0;
    if (scatter) {
        std::string sw = who + " KHR_materials_volume_scatter";
        auto old_name = vec3_field(ctx, *scatter, "multiscatterColor", sw);
        auto new_name = vec3_field(ctx, *scatter, "multiscatterColorFactor", sw);
        if (old_name && new_name)
            ctx.error(
                sw,
                "has both multiscatterColor and multiscatterColorFactor (one name of the draft's multi-scatter albedo)");
        multiscatter = old_name ? *old_name : new_name.value_or(glm::dvec3(0.0));
        if (glm::any(glm::lessThan(multiscatter, glm::dvec3(0.0))) ||
            glm::any(glm::greaterThan(multiscatter, glm::dvec3(1.0))))
            ctx.error(sw,
                      std::string(old_name ? "multiscatterColor" : "multiscatterColorFactor") + " must lie in [0, 1]");
        anisotropy = number_field(ctx, *scatter, "scatterAnisotropy", sw).value_or(0.0);
        if (!(anisotropy > -1.0 && anisotropy < 1.0)) ctx.error(sw, "scatterAnisotropy must lie in (-1, 1)");
        if (scatter->Has("multiscatterColorTexture"))
            ctx.warn_once("scatter-texture:" + who,
                          sw + ": multiscatterColorTexture is not read (the factor alone is used)");
    }
    return {transmission,         thickness,    ior,       med, scatter, attenuation_color,
            attenuation_distance, multiscatter, anisotropy};
}

/// The medium of a boundary material: SNELL_medium's coefficients, else the draft's scattering from the volume's
/// attenuation, else absorption alone.
void read_medium(Context& ctx, const MaterialExtensions& e, const std::string& who, Medium& medium) {
    const tinygltf::Value* med = e.med;
    const tinygltf::Value* scatter = e.scatter;
    const std::optional<glm::dvec3>& attenuation_color = e.attenuation_color;
    const std::optional<double>& attenuation_distance = e.attenuation_distance;
    const glm::dvec3& multiscatter = e.multiscatter;
    const double anisotropy = e.anisotropy;
    if (med) {
        std::string mw = who + " SNELL_medium";
        medium.sigma_s = vec3_field(ctx, *med, "sigmaS", mw).value_or(glm::dvec3(0.0));
        medium.sigma_a = vec3_field(ctx, *med, "sigmaA", mw).value_or(glm::dvec3(0.0));
        medium.g = number_field(ctx, *med, "g", mw).value_or(0.0);
        if (glm::any(glm::lessThan(medium.sigma_s, glm::dvec3(0.0))) ||
            glm::any(glm::lessThan(medium.sigma_a, glm::dvec3(0.0))))
            ctx.error(mw, "sigmaS and sigmaA must be >= 0");
        if (!(medium.g > -1.0 && medium.g < 1.0)) ctx.error(mw, "g must lie in (-1, 1)");
        // SNELL_medium states σ_s, σ_a and g exactly, the draft a perceived colour through an approximate
        // conversion that may still change: the project's own statement wins.
        if (scatter)
            ctx.warn_once("scatter-medium:" + who, who +
                                                       ": has both SNELL_medium and KHR_materials_volume_scatter: "
                                                       "SNELL_medium is used, KHR_materials_volume_scatter is ignored");
    } else if (scatter) {
        // σ_t from KHR_materials_volume's attenuation, which now counts scattering as well (the draft's "Attenuation").
        glm::dvec3 c = attenuation_color.value_or(glm::dvec3(1.0));
        glm::dvec3 sigma_t(0.0);
        if (attenuation_distance) {
            if (glm::any(glm::lessThanEqual(c, glm::dvec3(0.0))))
                ctx.error(who, "attenuationColor 0 with a finite attenuationDistance means infinite extinction");
            sigma_t = -glm::log(c) / *attenuation_distance;
        }
        apply_volume_scatter(medium, sigma_t, multiscatter, anisotropy);
        if (!glm::any(glm::greaterThan(medium.sigma_s, glm::dvec3(0.0))))
            ctx.warn(
                who +
                ": KHR_materials_volume_scatter gives sigma_s = 0 (multiscatterColor 0 or no attenuationDistance): "
                "nothing will single-scatter");
    } else {
        // Absorption only, from the ratified volume extension: sigma_a = -ln(c)/d (infinite d: no absorption).
        glm::dvec3 c = attenuation_color.value_or(glm::dvec3(1.0));
        if (attenuation_distance) {
            if (glm::any(glm::lessThanEqual(c, glm::dvec3(0.0))))
                ctx.error(who, "attenuationColor 0 with a finite attenuationDistance means infinite absorption");
            medium.sigma_a = -glm::log(c) / *attenuation_distance;
        }
        ctx.warn(who + ": no SNELL_medium, so sigma_s = 0 and nothing will single-scatter (absorption only)");
    }
}

}  // namespace

void check_textures(const Context& ctx, const tinygltf::Model& m) {
    for (size_t t = 0; t < m.textures.size(); ++t) {
        const tinygltf::Texture& tex = m.textures[t];
        if (tex.source < -1 || tex.source >= int(m.images.size()))
            ctx.error(idx("textures", t), "image source " + std::to_string(tex.source) + " does not exist");
        if (tex.sampler < -1 || tex.sampler >= int(m.samplers.size()))
            ctx.error(idx("textures", t), "sampler " + std::to_string(tex.sampler) + " does not exist");
    }
}

ParsedMaterial parse_material(Context& ctx, const tinygltf::Model& m, int index) {
    ParsedMaterial out;
    if (index < 0) {  // glTF default material: white, opaque
        out.material.name = "default";
        out.material.albedo = glm::vec3(1.0f);
        return out;
    }
    const tinygltf::Material& mat = m.materials[size_t(index)];
    std::string who = named("materials", size_t(index), mat.name);
    out.material.name = mat.name.empty() ? idx("materials", size_t(index)) : mat.name;

    glm::vec3 albedo = base_color(ctx, m, mat, who);
    const MaterialExtensions e = read_extensions(ctx, mat, who);
    const double transmission = e.transmission, thickness = e.thickness, ior = e.ior;
    const tinygltf::Value* scatter = e.scatter;

    bool boundary = transmission > 0 && thickness > 0;
    if (!boundary) {
        if (scatter)
            ctx.warn_once("scatter-opaque:" + who,
                          who + ": KHR_materials_volume_scatter is ignored: the material is not a medium "
                                "boundary (it needs transmission and a volume thickness)");
        if (mat.pbrMetallicRoughness.baseColorTexture.index >= 0) {
            albedo *= texture_mean(ctx, m, mat.pbrMetallicRoughness.baseColorTexture.index, who);
            ctx.warn_once("texture", "base colour textures are averaged to their mean colour (no texture lookups)");
        }
        out.material.kind = SurfaceKind::opaque;
        out.material.albedo = albedo;
        if (transmission > 0) {
            // Thin-walled glass (glTF's reading of transmission without a volume): a thin pane, docs/scene_format.md.
            if (ior == 0.0) ctx.error(who, "ior 0 (a perfect mirror in KHR_materials_ior) is invalid for a thin pane");
            out.material.kind = SurfaceKind::pane;
            out.material.transmission = transmission;
            out.material.ior = ior;
            const tinygltf::Value* tr = ext_object(mat.extensions, "KHR_materials_transmission");
            if (tr && tr->Has("transmissionTexture"))
                ctx.warn_once("transmission-texture:" + who,
                              who + ": transmissionTexture is not read (the factor alone is used)");
        }
        return out;
    }

    out.material.kind = SurfaceKind::boundary;
    if (ior == 0.0) ctx.error(who, "ior 0 (a perfect mirror in KHR_materials_ior) is invalid for a medium boundary");
    Medium& medium = out.medium;
    medium.name = out.material.name;
    medium.int_ior = ior;
    medium.ext_ior = 1.0;
    read_medium(ctx, e, who, medium);
    return out;
}

}  // namespace snell::gltf_detail
