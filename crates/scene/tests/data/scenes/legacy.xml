<?xml version="1.0"?>
<!-- A Mitsuba 0.6 style scene, upgraded on load. -->
<scene version="0.6.0">
    <integrator type="path">
        <integer name="maxDepth" value="8"/>
    </integrator>
    <sensor type="perspective">
        <string name="fovAxis" value="smaller"/>
        <transform name="toWorld">
            <lookAt origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sampleCount" value="16"/>
        </sampler>
    </sensor>
    <bsdf type="diffuse" id="a">
        <rgb name="diffuseReflectance" value="0.2, 0.3, 0.4"/>
    </bsdf>
    <bsdf type="roughplastic" id="b">
        <float name="intIOR" value="1.5"/>
        <rgb name="diffuseReflectance" value="0.5"/>
    </bsdf>
</scene>
