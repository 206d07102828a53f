<?xml version="1.0" encoding="utf-8"?>
<!-- Cornell box for the turbid / Mitsuba 3 (scalar_spectral) comparison.
     Box [-1,1]^3 built from rectangles, two cubes inside, rgb reflectances and an
     rgb ceiling light (rgb on an emitter = upsampled colour x D65 in Mitsuba).
     path integrator with the default max_depth (-1, unlimited) and rr_depth 5;
     hdrfilm with no rfilter, i.e. Mitsuba's default gaussian (stddev 0.5, radius 2).
     Render: turbid render cbox.xml -o cbox.exr -D spp=64 -D seed=0
             mitsuba -m scalar_spectral -D spp=64 -D seed=0 -o cbox.exr cbox.xml -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="seed" value="0"/>
    <default name="res" value="256"/>

    <integrator type="path">
        <integer name="rr_depth" value="5"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="39.3077"/>
        <string name="fov_axis" value="x"/>
        <transform name="to_world">
            <lookat origin="0, 0, 3.9" target="0, 0, 0" up="0, 1, 0"/>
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

    <bsdf type="diffuse" id="white">
        <rgb name="reflectance" value="0.725, 0.71, 0.68"/>
    </bsdf>
    <bsdf type="diffuse" id="red">
        <rgb name="reflectance" value="0.63, 0.065, 0.05"/>
    </bsdf>
    <bsdf type="diffuse" id="green">
        <rgb name="reflectance" value="0.14, 0.45, 0.091"/>
    </bsdf>

    <!-- floor (normal +Y) -->
    <shape type="rectangle">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <translate y="-1"/>
        </transform>
        <ref id="white"/>
    </shape>
    <!-- ceiling (normal -Y) -->
    <shape type="rectangle">
        <transform name="to_world">
            <rotate x="1" angle="90"/>
            <translate y="1"/>
        </transform>
        <ref id="white"/>
    </shape>
    <!-- back wall (normal +Z) -->
    <shape type="rectangle">
        <transform name="to_world">
            <translate z="-1"/>
        </transform>
        <ref id="white"/>
    </shape>
    <!-- left wall, red (normal +X; camera space +X is left, world -X is on the image's left) -->
    <shape type="rectangle">
        <transform name="to_world">
            <rotate y="1" angle="90"/>
            <translate x="-1"/>
        </transform>
        <ref id="red"/>
    </shape>
    <!-- right wall, green (normal -X) -->
    <shape type="rectangle">
        <transform name="to_world">
            <rotate y="1" angle="-90"/>
            <translate x="1"/>
        </transform>
        <ref id="green"/>
    </shape>

    <!-- tall box -->
    <shape type="cube">
        <transform name="to_world">
            <scale value="0.3, 0.6, 0.3"/>
            <rotate y="1" angle="20"/>
            <translate value="-0.35, -0.4, -0.3"/>
        </transform>
        <ref id="white"/>
    </shape>
    <!-- short box -->
    <shape type="cube">
        <transform name="to_world">
            <scale value="0.3"/>
            <rotate y="1" angle="-18"/>
            <translate value="0.35, -0.7, 0.3"/>
        </transform>
        <ref id="white"/>
    </shape>

    <!-- ceiling light: a small rectangle just below the ceiling, facing down -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.25"/>
            <rotate x="1" angle="90"/>
            <translate y="0.99"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0, 0, 0"/>
        </bsdf>
        <emitter type="area">
            <rgb name="radiance" value="17, 12, 4"/>
        </emitter>
    </shape>
</scene>
