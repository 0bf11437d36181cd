model M
  discrete Real x;
equation
  when time > 1 then
    x = 1;
  end if;
end M;
