<?xml version="1.0" encoding="utf-8"?>
<!-- Metals and plastics for the turbid / Mitsuba 3 (scalar_spectral) comparison: a gold bunny
     (measured eta, k), a rough gold sphere (Beckmann), a rough copper sphere (GGX, anisotropic),
     a plastic and a rough plastic sphere and a mirror, under an area light and a constant sky. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="seed" value="0"/>
    <default name="res" value="256"/>
    <integrator type="path">
        <integer name="max_depth" value="8"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world">
            <lookat origin="0, 1.8, 4.8" target="0, 0.45, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
            <integer name="seed" value="$seed"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
        </film>
    </sensor>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="4"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.4, 0.4, 0.4"/>
        </bsdf>
    </shape>
    <shape type="obj">
        <string name="filename" value="../../examples/meshes/stanford-bunny.obj"/>
        <transform name="to_world">
            <scale value="5"/>
            <translate value="0.1, -0.1667, 0.8"/>
        </transform>
        <bsdf type="conductor">
            <string name="material" value="Au"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="-1.5, 0.45, -0.3"/>
        <float name="radius" value="0.45"/>
        <bsdf type="roughconductor">
            <string name="material" value="Au"/>
            <string name="distribution" value="beckmann"/>
            <float name="alpha" value="0.25"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="-0.5, 0.45, -0.6"/>
        <float name="radius" value="0.45"/>
        <bsdf type="roughconductor">
            <string name="material" value="Cu"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha_u" value="0.05"/>
            <float name="alpha_v" value="0.3"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="0.5, 0.45, -0.6"/>
        <float name="radius" value="0.45"/>
        <bsdf type="plastic">
            <rgb name="diffuse_reflectance" value="0.1, 0.3, 0.7"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="1.5, 0.45, -0.3"/>
        <float name="radius" value="0.45"/>
        <bsdf type="roughplastic">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.15"/>
            <rgb name="diffuse_reflectance" value="0.7, 0.2, 0.1"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.8, 0.5, 1"/>
            <translate value="0, 0.8, -1.6"/>
        </transform>
        <bsdf type="conductor"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.6"/>
            <rotate x="1" angle="90"/>
            <translate y="3"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="12, 11, 9"/>
        </emitter>
    </shape>
    <emitter type="constant">
        <rgb name="radiance" value="0.3, 0.32, 0.35"/>
    </emitter>
</scene>
