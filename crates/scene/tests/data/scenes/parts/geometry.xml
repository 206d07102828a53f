<scene version="3.0.0">
    <shape type="obj" id="quad">
        <!-- found through the <path> of the including file -->
        <string name="filename" value="quad.obj"/>
        <ref id="white"/>
        <medium type="homogeneous" name="interior"/>
        <ref name="exterior" id="water"/>
    </shape>
</scene>
