<robot name="no_links">
</robot>
