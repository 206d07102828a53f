<?xml version="1.0" encoding="utf-8"?>
<!-- Glass for the turbid / Mitsuba 3 (scalar_spectral) comparison: a smooth BK7 sphere, a rough
     (GGX) glass sphere, a thin dielectric pane and a glass bunny on a checker-free diffuse floor,
     lit by a rectangle area light and a constant sky. path integrator, box filter. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="seed" value="0"/>
    <default name="res" value="256"/>
    <integrator type="path">
        <integer name="max_depth" value="12"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 1.6, 4.5" target="0, 0.5, 0" up="0, 1, 0"/>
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
            <rgb name="reflectance" value="0.5, 0.45, 0.4"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="4"/>
            <translate z="-2"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.2, 0.35, 0.6"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="-1.1, 0.5, 0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="dielectric">
            <string name="int_ior" value="bk7"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="1.1, 0.5, 0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="roughdielectric">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.2"/>
            <float name="int_ior" value="1.5"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.4, 0.5, 1"/>
            <translate value="0, 0.5, -0.9"/>
        </transform>
        <bsdf type="thindielectric"/>
    </shape>
    <shape type="obj">
        <string name="filename" value="../../examples/meshes/stanford-bunny.obj"/>
        <transform name="to_world">
            <scale value="4"/>
            <translate value="0.05, -0.133, 0.9"/>
        </transform>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.33"/>
        </bsdf>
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
