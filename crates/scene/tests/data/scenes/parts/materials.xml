<scene version="3.0.0">
    <bsdf type="diffuse" id="white">
        <float name="reflectance" value="$r"/>
    </bsdf>
    <medium type="homogeneous" id="water"/>
    <include filename="deeper/mirror.xml" name="mirror_slot"/>
</scene>
