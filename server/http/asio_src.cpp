// Asio and Beast compiled once, here, instead of inline in every file that includes them
// (BOOST_ASIO_SEPARATE_COMPILATION and BOOST_BEAST_SEPARATE_COMPILATION): the server's
// translation units build faster.
#include <boost/asio/impl/src.hpp>
#include <boost/beast/src.hpp>
