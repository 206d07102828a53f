<?xml version="1.0" encoding="utf-8"?>
<!-- Spheres, a flat-shaded bunny and a disk floor under the other emitters:
     point (one-number <spectrum> intensity = equal-energy spectrum, slightly pink on the film),
     spot (<rgb> intensity, cutoff_angle / beam_width, to_world lookat),
     directional (<float> irradiance = D65 scaled to film (v,v,v)),
     envmap (tests/scenes/sky.exr, 64x32 lat-long, made by bench/mitsuba/make_sky.py; scale, to_world).
     direct integrator (1 emitter + 1 BSDF sample, MIS); tent filter; 320x240, fov on x.
     The floor disk is rotated to face down and then flipped (flip_normals) to face up.
     One sphere is placed with center/radius, another with to_world. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="seed" value="0"/>

    <integrator type="direct"/>

    <sensor type="perspective">
        <float name="fov" value="50"/>
        <transform name="to_world">
            <lookat origin="0, 1.8, 5.0" target="0, 0.8, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
            <integer name="seed" value="$seed"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="320"/>
            <integer name="height" value="240"/>
            <rfilter type="tent"/>
        </film>
    </sensor>

    <!-- floor: unit disk scaled to radius 3, rotated to face -Y, then flipped to face +Y -->
    <shape type="disk">
        <boolean name="flip_normals" value="true"/>
        <transform name="to_world">
            <scale value="3"/>
            <rotate x="1" angle="90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.6, 0.6, 0.55"/>
        </bsdf>
    </shape>

    <shape type="sphere">
        <point name="center" value="-1.3, 0.5, 0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.8, 0.15, 0.1"/>
        </bsdf>
    </shape>

    <shape type="sphere">
        <transform name="to_world">
            <scale value="0.7"/>
            <translate value="0, 0.7, -0.4"/>
        </transform>
        <bsdf type="diffuse">
            <float name="reflectance" value="0.8"/>
        </bsdf>
    </shape>

    <shape type="sphere">
        <point name="center" value="1.3, 0.4, 0.5"/>
        <float name="radius" value="0.4"/>
        <bsdf type="diffuse">
            <spectrum name="reflectance" value="400:0.1, 450:0.7, 500:0.5, 550:0.1, 700:0.05"/>
        </bsdf>
    </shape>

    <shape type="obj">
        <string name="filename" value="../../examples/meshes/stanford-bunny.obj"/>
        <boolean name="face_normals" value="true"/>
        <transform name="to_world">
            <scale value="5"/>
            <rotate y="1" angle="-30"/>
            <translate value="0.2, -0.1667, 1.4"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.8, 0.7, 0.2"/>
        </bsdf>
    </shape>

    <emitter type="point">
        <point name="position" value="-2.0, 2.5, 1.5"/>
        <spectrum name="intensity" value="6"/>
    </emitter>

    <emitter type="spot">
        <transform name="to_world">
            <lookat origin="1.5, 4.0, 2.0" target="0, 0.7, -0.4" up="0, 1, 0"/>
        </transform>
        <rgb name="intensity" value="40, 32, 20"/>
        <float name="cutoff_angle" value="15"/>
        <float name="beam_width" value="10"/>
    </emitter>

    <emitter type="directional">
        <vector name="direction" value="0.4, -1, -0.3"/>
        <float name="irradiance" value="0.7"/>
    </emitter>

    <emitter type="envmap">
        <string name="filename" value="sky.exr"/>
        <float name="scale" value="0.6"/>
        <transform name="to_world">
            <rotate y="1" angle="40"/>
        </transform>
    </emitter>
</scene>
