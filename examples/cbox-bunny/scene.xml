<?xml version="1.0" encoding="utf-8"?>
<!-- turbid's first example: a Cornell box with the Stanford bunny, lit by a warm ceiling light.
     Render it with the first command of README.md.
     Options:  -D spp=256 (samples per pixel), -D res=512 (image size), or the spp and seed flags.
     The same file renders in Mitsuba 3: mitsuba -m scalar_spectral examples/cbox-bunny/scene.xml -->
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

    <!-- the Stanford bunny (Stanford 3D Scanning Repository), scaled 8x, sitting on the floor -->
    <shape type="obj">
        <string name="filename" value="../meshes/stanford-bunny.obj"/>
        <transform name="to_world">
            <scale value="8"/>
            <translate value="0.136, -1.267, 0.1"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.8, 0.75, 0.55"/>
        </bsdf>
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
