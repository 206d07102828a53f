<?xml version="1.0" encoding="utf-8"?>
<!-- A rough gold bunny for the turbid / Mitsuba 3 (scalar_spectral) comparison (issue 3's
     "rough-gold bunny scene"): the Stanford bunny as a GGX roughconductor (alpha 0.2) with
     gold's measured eta and k, on a diffuse floor, lit by a rectangle area light and a constant
     sky. path integrator, max_depth 8; box filter. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="seed" value="0"/>
    <default name="res" value="256"/>
    <integrator type="path">
        <integer name="max_depth" value="8"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="35"/>
        <transform name="to_world">
            <lookat origin="0.3, 1.6, 4.2" target="0, 0.6, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
            <integer name="seed" value="$seed"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="4"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.45, 0.42, 0.38"/>
        </bsdf>
    </shape>
    <shape type="obj">
        <string name="filename" value="../../examples/meshes/stanford-bunny.obj"/>
        <transform name="to_world">
            <scale value="9"/>
            <translate value="0.15, -0.3, 0"/>
        </transform>
        <bsdf type="roughconductor">
            <string name="material" value="Au"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.2"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.6"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.0, 3.0, 1.0"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="14, 13, 11"/>
        </emitter>
    </shape>
    <emitter type="constant">
        <rgb name="radiance" value="0.3, 0.32, 0.36"/>
    </emitter>
</scene>
