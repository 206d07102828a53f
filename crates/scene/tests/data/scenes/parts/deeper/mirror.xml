<bsdf version="3.0.0" type="conductor" id="mirror">
    <spectrum name="eta" filename="flat.spd"/>
</bsdf>
