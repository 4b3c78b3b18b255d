<!-- BSDFs shared by scenes/mitsuba/disk.xml, read there by <include>. The standing disks'
     are two-sided: Mitsuba's BSDFs are black from behind, musa's are not. -->
<scene version="3.0.0">
    <bsdf type="diffuse" id="paper"><rgb name="reflectance" value="0.6, 0.6, 0.55"/></bsdf>
    <bsdf type="twosided" id="teal">
        <bsdf type="diffuse"><rgb name="reflectance" value="0.1, 0.5, 0.45"/></bsdf>
    </bsdf>
    <bsdf type="twosided" id="copper">
        <bsdf type="roughconductor">
            <string name="material" value="Cu"/>
            <float name="alpha" value="0.4"/>
        </bsdf>
    </bsdf>
</scene>
